#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine and runs every test: the Release build with warnings as
# errors (with the Python module and its tests), an AddressSanitizer + UBSan build, and the
# consumer projects (find_package, add_subdirectory, pkg-config). Usage: bash scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
jobs=$(nproc)

bash scripts/install-dependencies.sh

echo "== Formatting (clang-format, .clang-format; lines within 100 columns) =="
bash scripts/check-format.sh
bash scripts/check-line-length.sh

echo "== Release build (warnings are errors) =="
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DHANDSEG_WARNINGS_AS_ERRORS=ON \
  -DHANDSEG_WITH_OPENNI2=ON -DHANDSEG_WITH_FFTW=ON -DHANDSEG_WITH_PYTHON=ON \
  -DHANDSEG_WITH_FREENECT=ON -DHANDSEG_WITH_ROS=ON -DCMAKE_INSTALL_PREFIX="$root/build/install" \
  >/dev/null
cmake --build build/release -j "$jobs"
ctest --test-dir build/release --output-on-failure -j "$jobs"

echo "== Install, and consumer projects =="
cmake --install build/release >/dev/null
cmake -S tests/consumer/installed -B build/consumer-installed -G Ninja -DWITH_OPENNI2=ON \
  -DWITH_FREENECT=ON -DCMAKE_PREFIX_PATH="$root/build/install" >/dev/null
cmake --build build/consumer-installed
./build/consumer-installed/consumer
./build/consumer-installed/consumer_segment
./build/consumer-installed/consumer_openni2
./build/consumer-installed/consumer_freenect
oni="$root/../shared/data/oni/Captured.oni"
if [ -f "$oni" ]; then
  ./build/consumer-installed/consumer_openni2 "$oni"
else
  echo "real recording not found at $oni: skipped"
fi
# The ROS node from the install prefix, through roslaunch, as docs/ros.md sets it up.
bash tests/ros/run_launch_test.sh build/release/ros/handseg_ros_node_test "$root/build/install"
python_dir=$(/usr/bin/python3 -c \
  'import sys; v = sys.version_info; print(f"lib/python{v[0]}.{v[1]}/dist-packages")')
PYTHONPATH="$root/build/install/$python_dir" /usr/bin/python3 -c 'import handseg
s = handseg.Segmenter()
print("installed Python module:", handseg.__file__, "default model of", s.trees, "trees")'
# pkg-config users: the same consumers, compiled and linked by the flags handseg.pc gives.
export PKG_CONFIG_PATH="$root/build/install/lib/pkgconfig${PKG_CONFIG_PATH:+:$PKG_CONFIG_PATH}"
# handseg.pc links the OpenCV modules the library uses, not every module opencv4.pc lists.
handseg_libs=$(pkg-config --libs handseg)
case "$handseg_libs" in
  *opencv_dnn*|*opencv_ml*|*opencv_videoio*)
    echo "handseg.pc links OpenCV modules the library does not use: $handseg_libs" >&2
    exit 1;;
esac
g++ tests/consumer/consumer.cpp -o build/consumer-pkgconfig $(pkg-config --cflags --libs handseg)
./build/consumer-pkgconfig
g++ tests/consumer/consumer_openni2.cpp -o build/consumer-pkgconfig-openni2 \
  $(pkg-config --cflags --libs handseg-openni2)
./build/consumer-pkgconfig-openni2
g++ tests/consumer/consumer_freenect.cpp -o build/consumer-pkgconfig-freenect \
  $(pkg-config --cflags --libs handseg-freenect)
./build/consumer-pkgconfig-freenect
cmake -S tests/consumer/subdirectory -B build/consumer-subdirectory -G Ninja \
  -DHANDSEG_SOURCE_DIR="$root" >/dev/null
cmake --build build/consumer-subdirectory
./build/consumer-subdirectory/consumer

# Built with clang (the Release build is gcc's: the headers must build and link with both), and
# without OpenNI2, libfreenect, FFTW, Python and ROS, which also shows that everything but the
# camera components works without them, and tests OpenCV's transform for the Gabor bank.
echo "== clang, AddressSanitizer + UndefinedBehaviorSanitizer build (warnings are errors)," \
  "without OpenNI2, libfreenect, FFTW, Python, ROS =="
CC=clang CXX=clang++ cmake -S . -B build/sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DHANDSEG_SANITIZE=ON -DHANDSEG_WARNINGS_AS_ERRORS=ON -DHANDSEG_WITH_OPENNI2=OFF \
  -DHANDSEG_WITH_FFTW=OFF -DHANDSEG_WITH_PYTHON=OFF -DHANDSEG_WITH_FREENECT=OFF \
  -DHANDSEG_WITH_ROS=OFF -DHANDSEG_BUILD_BENCHMARKS=OFF -DHANDSEG_BUILD_EXAMPLES=OFF >/dev/null
cmake --build build/sanitize -j "$jobs"
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build/sanitize --output-on-failure -j "$jobs"

echo "== Fuzzing: the model, table and camera file readers, 20000 inputs each from a fixed seed =="
RUNS=20000 bash scripts/fuzz.sh

echo "all tests passed"
