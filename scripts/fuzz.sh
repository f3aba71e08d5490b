#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) and runs each on a copy of its seed corpus in
# fuzz/corpus/: for SECONDS (default 60), or with RUNS=N for N inputs from a fixed seed (what CI
# does: the same inputs every time). A crash stops with the input that caused it saved as crash-*
# in build/fuzz/; once fixed, add it to the target's fuzz/corpus/ folder, so that every later run
# (CI's included) tries it first.
# Usage: bash scripts/fuzz.sh [SECONDS]    or    RUNS=20000 bash scripts/fuzz.sh
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
if [ -n "${RUNS:-}" ]; then
  limit=(-runs="$RUNS" -seed=1) what="$RUNS inputs"
else
  limit=(-max_total_time="$seconds") what="$seconds s"
fi
build=build/fuzz
CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DHANDSEG_SANITIZE=ON -DHANDSEG_FUZZ=ON -DHANDSEG_WITH_OPENNI2=OFF -DHANDSEG_WITH_FFTW=OFF \
  -DHANDSEG_BUILD_TESTS=OFF -DHANDSEG_BUILD_TOOLS=OFF -DHANDSEG_BUILD_EXAMPLES=OFF \
  -DHANDSEG_BUILD_BENCHMARKS=OFF -DHANDSEG_INSTALL=OFF >/dev/null
cmake --build "$build" -j "$(nproc)" --target model_file_fuzzer table_fuzzer camera_file_fuzzer \
  oni_recording_fuzzer frame_buffers_fuzzer image_message_fuzzer
for target in model_file table camera_file oni_recording frame_buffers image_message; do
  corpus=$build/corpus/$target
  rm -rf "$corpus" && mkdir -p "$corpus"
  case $target in
    model_file) seeds=fuzz/corpus/model ;; table) seeds=fuzz/corpus/table ;;
    camera_file) seeds=fuzz/corpus/camera ;;
    oni_recording) seeds=fuzz/corpus/oni ;; frame_buffers) seeds=fuzz/corpus/frame_buffers ;;
    image_message) seeds=fuzz/corpus/image_message ;;
  esac
  cp "$seeds"/* "$corpus"/
  echo "== $target: $what =="
  (cd "$build" && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    "./fuzz/${target}_fuzzer" "${limit[@]}" -max_len=65536 -timeout=10 -rss_limit_mb=4096 \
    -print_final_stats=1 "corpus/$target" 2>&1 |
    grep -E "^(stat::number_of_executed_units|stat::peak_rss|#[0-9]+ +DONE)|ERROR|SUMMARY" || true)
  found=$(find "$build" -maxdepth 1 \( -name 'crash-*' -o -name 'timeout-*' -o -name 'oom-*' \
    -o -name 'leak-*' \))
  if [ -n "$found" ]; then echo "$target: it failed on $found" >&2; exit 1; fi
done
echo "fuzzing found nothing"
