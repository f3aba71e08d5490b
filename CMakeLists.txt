cmake_minimum_required(VERSION 3.16)
project(handseg VERSION 0.1.0 DESCRIPTION "Hand segmentation on RGB-D images with a random forest"
        LANGUAGES CXX)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(HANDSEG_TOP_LEVEL ON)
else()
  set(HANDSEG_TOP_LEVEL OFF)
endif()

option(HANDSEG_BUILD_TESTS "Build the tests" ${HANDSEG_TOP_LEVEL})
option(HANDSEG_BUILD_TOOLS "Build the handseg command-line tool" ${HANDSEG_TOP_LEVEL})
option(HANDSEG_BUILD_EXAMPLES "Build the examples" ${HANDSEG_TOP_LEVEL})
option(HANDSEG_BUILD_BENCHMARKS "Build the benchmarks" ${HANDSEG_TOP_LEVEL})
option(HANDSEG_INSTALL "Generate the install target" ${HANDSEG_TOP_LEVEL})
option(HANDSEG_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(HANDSEG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HANDSEG_FUZZ "Build the libFuzzer targets in fuzz/ (clang, with HANDSEG_SANITIZE)" OFF)
set(HANDSEG_WITH_OPENNI2 AUTO CACHE STRING
    "Build the OpenNI2 camera component: AUTO (when libopenni2-dev is found), ON, OFF")
set_property(CACHE HANDSEG_WITH_OPENNI2 PROPERTY STRINGS AUTO ON OFF)
set(HANDSEG_WITH_FFTW AUTO CACHE STRING
    "Gabor DFTs by FFTW (GPL-2+), not cv::dft: AUTO (when libfftw3-dev is found), ON, OFF")
set_property(CACHE HANDSEG_WITH_FFTW PROPERTY STRINGS AUTO ON OFF)
set(HANDSEG_WITH_FREENECT AUTO CACHE STRING
    "Build the libfreenect camera component: AUTO (when libfreenect-dev is found), ON, OFF")
set_property(CACHE HANDSEG_WITH_FREENECT PROPERTY STRINGS AUTO ON OFF)
# The Python module and the ROS node are for a top-level build; a project that adds handseg
# with add_subdirectory gets the library (and its camera components) unless it asks for them.
if(HANDSEG_TOP_LEVEL)
  set(handseg_integrations_default AUTO)
else()
  set(handseg_integrations_default OFF)
endif()
set(HANDSEG_WITH_ROS ${handseg_integrations_default} CACHE STRING
    "Build the ROS 1 node and nodelet: AUTO (when Debian's ROS packages are found), ON, OFF")
set_property(CACHE HANDSEG_WITH_ROS PROPERTY STRINGS AUTO ON OFF)
set(HANDSEG_WITH_PYTHON ${handseg_integrations_default} CACHE STRING
    "Build the Python module: AUTO (when pybind11-dev is found), ON, OFF")
set_property(CACHE HANDSEG_WITH_PYTHON PROPERTY STRINGS AUTO ON OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

function(handseg_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(HANDSEG_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

if(HANDSEG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(HANDSEG_FUZZ)  # coverage for libFuzzer's guidance in everything the targets call
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# The library: the API in include/handseg/<component>/, the engine compiled from
# src/<component>/ with its private headers beside it. Three components, each a static library
# (docs/components.md): runtime (frames, features, the forest's inference, segmentation,
# tracking, files), training (trainer, binning, labeling, evaluation; needs runtime) and synth
# (the scene generator, the only user of Eigen; needs runtime). handseg::handseg is all three.
add_library(handseg_runtime
  src/core/atomic_file.cpp
  src/core/frame_buffers.cpp
  src/core/thread_pool.cpp
  src/core/huge_page_allocator.cpp
  src/core/simd_level.cpp
  src/segment/no_depth_anchor.cpp
  src/segment/segmenter.cpp
  src/segment/hand_tracker.cpp
  src/segment/roi.cpp
  src/forest/early_exit.cpp
  src/forest/forest.cpp
  src/forest/feature_matrix.cpp
  src/forest/simd_tile_walk.cpp
  src/forest/simd_walk.cpp
  src/features/simd_depth_features.cpp
  src/features/gabor_at_pixels.cpp
  src/features/gabor_bank.cpp
  src/features/depth_probe_table.cpp
  src/features/complex_dft.cpp
  src/features/spectrum_product.cpp
  src/features/color_rows.cpp
  src/features/color_constancy.cpp
  src/features/depth_registration.cpp
  src/features/color_smoothing.cpp
  src/features/custom_extractors.cpp
  src/features/extractor_catalog.cpp
  src/features/feature_choice.cpp
  src/io/model_check.cpp
  src/io/model_file.cpp
  src/io/camera_file.cpp
  src/io/dataset.cpp
  src/io/frame_io.cpp
  src/io/default_model.cpp
  src/io/session_writer.cpp
  src/camera/folder_grabber.cpp
  src/camera/oni_recording_info.cpp
)
add_library(handseg_training
  src/forest/forest_trainer.cpp
  src/forest/simd_binning.cpp
  src/forest/binned_matrix.cpp
  src/labeling/nearest_labeling.cpp
  src/labeling/reference_labeling.cpp
  src/labeling/training_points.cpp
  src/eval/threshold_sweep.cpp
  src/pipeline/evaluate_model.cpp
  src/pipeline/train_model.cpp
  src/pipeline/measure_depth_registration.cpp
  src/pipeline/tabular_model.cpp
  src/pipeline/frame_changes.cpp
)
add_library(handseg_synth
  src/synth/scene.cpp
  src/synth/scene_writer.cpp
  src/camera/synthetic_grabber.cpp
)
set(handseg_components runtime training synth)
foreach(component IN LISTS handseg_components)
  add_library(handseg::${component} ALIAS handseg_${component})
  set_target_properties(handseg_${component} PROPERTIES POSITION_INDEPENDENT_CODE ON
                        EXPORT_NAME ${component})
  target_include_directories(handseg_${component} PRIVATE ${PROJECT_SOURCE_DIR}/src)  # engine
  handseg_warnings(handseg_${component})
endforeach()
target_compile_features(handseg_runtime PUBLIC cxx_std_17)
target_include_directories(handseg_runtime PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(handseg_runtime PUBLIC opencv_core opencv_imgproc opencv_imgcodecs
                                             Threads::Threads)
target_link_libraries(handseg_training PUBLIC handseg_runtime)
target_link_libraries(handseg_synth PUBLIC handseg_runtime
                                    PRIVATE $<BUILD_INTERFACE:Eigen3::Eigen>)
add_library(handseg INTERFACE)
add_library(handseg::handseg ALIAS handseg)
set_target_properties(handseg PROPERTIES EXPORT_NAME handseg)
target_link_libraries(handseg INTERFACE handseg_runtime handseg_training handseg_synth)
# The default model (docs/default-model.md): installed under share/handseg/models; a build that
# is not installed finds it in the source tree.
set(handseg_model_dirs
    "HANDSEG_INSTALLED_MODEL_DIR=\"${CMAKE_INSTALL_FULL_DATADIR}/handseg/models\""
    "HANDSEG_SOURCE_MODEL_DIR=\"${PROJECT_SOURCE_DIR}/models\"")
set_source_files_properties(src/io/default_model.cpp PROPERTIES COMPILE_DEFINITIONS
                            "${handseg_model_dirs}")

# FFTW for the Gabor bank's transforms, 2.6-3.7x faster than cv::dft here (docs/performance.md).
# FFTW is GPL-2+: a program linking a handseg built with it is bound by the GPL. OFF keeps
# OpenCV's transform; the results agree up to float rounding.
set(HANDSEG_HAS_FFTW OFF)
if(NOT HANDSEG_WITH_FFTW STREQUAL "OFF")
  find_path(FFTW3_INCLUDE_DIR fftw3.h)
  find_library(FFTW3F_LIBRARY fftw3f)
  if(FFTW3_INCLUDE_DIR AND FFTW3F_LIBRARY)
    set(HANDSEG_HAS_FFTW ON)
  elseif(HANDSEG_WITH_FFTW STREQUAL "ON")
    message(FATAL_ERROR
            "handseg: HANDSEG_WITH_FFTW=ON but FFTW is not found (apt-get install libfftw3-dev)")
  endif()
endif()
# The color rows' kernels give one value to the last bit, scalar or AVX2: no fused multiply-add.
set_source_files_properties(src/features/color_rows.cpp PROPERTIES COMPILE_OPTIONS
                            -ffp-contract=off)
if(HANDSEG_HAS_FFTW)
  target_include_directories(handseg_runtime SYSTEM PRIVATE ${FFTW3_INCLUDE_DIR})
  target_link_libraries(handseg_runtime PRIVATE ${FFTW3F_LIBRARY})
  set_source_files_properties(src/features/complex_dft.cpp PROPERTIES COMPILE_DEFINITIONS
                              HANDSEG_HAVE_FFTW=1)
  message(STATUS "handseg: Gabor transforms by FFTW (GPL-2+; -DHANDSEG_WITH_FFTW=OFF for OpenCV's)")
else()
  message(STATUS
          "handseg: Gabor transforms by OpenCV's cv::dft (HANDSEG_WITH_FFTW=${HANDSEG_WITH_FFTW})")
endif()

# An optional camera component handseg::<name>: one source file in src/camera/<name>/ on a
# system library found by one header and one library (AUTO / ON / OFF as HANDSEG_WITH_<NAME>).
# Sets HANDSEG_HAS_<NAME>, <NAME>_INCLUDE_DIR and <NAME>_LIBRARY.
function(handseg_camera_component name upper header suffix library package)
  set(HANDSEG_HAS_${upper} OFF PARENT_SCOPE)
  if(HANDSEG_WITH_${upper} STREQUAL "OFF")
    message(STATUS "handseg: handseg::${name} not built (HANDSEG_WITH_${upper}=OFF)")
    return()
  endif()
  find_path(${upper}_INCLUDE_DIR ${header} PATH_SUFFIXES ${suffix})
  find_library(${upper}_LIBRARY ${library})
  if(NOT ${upper}_INCLUDE_DIR OR NOT ${upper}_LIBRARY)
    if(HANDSEG_WITH_${upper} STREQUAL "ON")
      message(FATAL_ERROR
              "handseg: HANDSEG_WITH_${upper}=ON but ${header} is not found (apt-get install "
              "${package})")
    endif()
    message(STATUS "handseg: handseg::${name} not built: it needs ${package}")
    return()
  endif()
  add_library(handseg_${name} src/camera/${name}/${name}_grabber.cpp)
  add_library(handseg::${name} ALIAS handseg_${name})
  set_target_properties(handseg_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${name})
  target_include_directories(handseg_${name} SYSTEM PRIVATE ${${upper}_INCLUDE_DIR})
  target_link_libraries(handseg_${name} PUBLIC handseg::runtime PRIVATE ${${upper}_LIBRARY})
  handseg_warnings(handseg_${name})
  set(HANDSEG_HAS_${upper} ON PARENT_SCOPE)
  message(STATUS "handseg: building handseg::${name}")
endfunction()
# OpenNI2 cameras and .oni recordings; Kinect v1 through libfreenect (docs/cameras.md).
handseg_camera_component(openni2 OPENNI2 OpenNI.h openni2 OpenNI2 libopenni2-dev)
handseg_camera_component(freenect FREENECT libfreenect.h libfreenect freenect libfreenect-dev)

if(HANDSEG_BUILD_TOOLS OR HANDSEG_BUILD_TESTS)
  add_subdirectory(tools/handseg)
endif()

if(HANDSEG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The optional Python module (docs/python.md), with pybind11 from Debian's pybind11-dev.
set(HANDSEG_HAS_PYTHON OFF)
if(NOT HANDSEG_WITH_PYTHON STREQUAL "OFF")
  set(PYBIND11_FINDPYTHON ON)  # CMake's FindPython, for Python_EXECUTABLE below
  if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    # Debian's, where python3-numpy and python3-sklearn live
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(pybind11 2.6 CONFIG QUIET)
  if(pybind11_FOUND)
    set(HANDSEG_HAS_PYTHON ON)
  elseif(HANDSEG_WITH_PYTHON STREQUAL "ON")
    message(FATAL_ERROR
            "handseg: HANDSEG_WITH_PYTHON=ON but pybind11 is not found (apt-get install "
            "pybind11-dev python3-dev)")
  endif()
endif()
if(HANDSEG_HAS_PYTHON)
  add_subdirectory(python)
  message(STATUS "handseg: building the Python module for ${Python_EXECUTABLE}")
else()
  message(STATUS
          "handseg: Python module not built (HANDSEG_WITH_PYTHON=${HANDSEG_WITH_PYTHON}); it needs "
          "pybind11-dev")
endif()

# The optional ROS 1 node (docs/ros.md), on Debian's ROS packages.
set(HANDSEG_HAS_ROS OFF)
if(NOT HANDSEG_WITH_ROS STREQUAL "OFF")
  find_package(roscpp CONFIG QUIET)
  if(roscpp_FOUND)  # message_filters' package requires roscpp's
    find_package(message_filters CONFIG QUIET)
  endif()
  find_library(NODELET_LIBRARY nodeletlib)
  find_path(NODELET_INCLUDE_DIR nodelet/nodelet.h)
  find_path(SENSOR_MSGS_INCLUDE_DIR sensor_msgs/Image.h)
  if(roscpp_FOUND AND message_filters_FOUND AND NODELET_LIBRARY AND NODELET_INCLUDE_DIR AND
     SENSOR_MSGS_INCLUDE_DIR)
    set(HANDSEG_HAS_ROS ON)
  elseif(HANDSEG_WITH_ROS STREQUAL "ON")
    message(FATAL_ERROR
            "handseg: HANDSEG_WITH_ROS=ON but ROS is not found (apt-get install ros-core-dev "
            "libroscpp-dev libsensor-msgs-dev libmessage-filters-dev libnodeletlib-dev)")
  endif()
endif()
if(HANDSEG_HAS_ROS)
  add_subdirectory(ros)
  message(STATUS "handseg: building the ROS 1 node and nodelet")
else()
  message(STATUS "handseg: ROS node not built (HANDSEG_WITH_ROS=${HANDSEG_WITH_ROS})")
endif()

if(HANDSEG_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(HANDSEG_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "handseg: HANDSEG_FUZZ needs clang (libFuzzer): CXX=clang++")
  endif()
  add_subdirectory(fuzz)
endif()

if(HANDSEG_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  find_package(OpenCV QUIET COMPONENTS ml)
  if(benchmark_FOUND AND OpenCV_ml_FOUND)
    add_subdirectory(benchmarks)
  else()
    message(STATUS "handseg: Google Benchmark or OpenCV ml not found, benchmarks are not built")
  endif()
endif()

if(HANDSEG_INSTALL)
  include(CMakePackageConfigHelpers)
  install(TARGETS handseg_runtime handseg_training handseg_synth handseg EXPORT handsegTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  include(cmake/installed_headers.cmake)  # the list of installed headers
  foreach(header IN LISTS HANDSEG_INSTALLED_HEADERS)
    get_filename_component(folder ${header} DIRECTORY)
    install(FILES include/${header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${folder})
  endforeach()
  install(FILES models/default.model models/realtime.model DESTINATION
          ${CMAKE_INSTALL_DATADIR}/handseg/models)
  install(EXPORT handsegTargets NAMESPACE handseg:: DESTINATION
          ${CMAKE_INSTALL_LIBDIR}/cmake/handseg)
  if(HANDSEG_HAS_OPENNI2)
    install(TARGETS handseg_openni2 EXPORT handsegOpenNI2Targets
            ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
            LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
    install(EXPORT handsegOpenNI2Targets NAMESPACE handseg:: DESTINATION
            ${CMAKE_INSTALL_LIBDIR}/cmake/handseg)
    install(FILES include/handseg/camera/openni2_grabber.hpp DESTINATION
            ${CMAKE_INSTALL_INCLUDEDIR}/handseg/camera)
  endif()
  if(HANDSEG_HAS_FREENECT)
    install(TARGETS handseg_freenect EXPORT handsegFreenectTargets
            ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
            LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
    install(EXPORT handsegFreenectTargets NAMESPACE handseg:: DESTINATION
            ${CMAKE_INSTALL_LIBDIR}/cmake/handseg)
    install(FILES include/handseg/camera/freenect_grabber.hpp DESTINATION
            ${CMAKE_INSTALL_INCLUDEDIR}/handseg/camera)
  endif()
  configure_package_config_file(cmake/handsegConfig.cmake.in
    ${PROJECT_BINARY_DIR}/handsegConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/handseg)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/handsegConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/handsegConfig.cmake
          ${PROJECT_BINARY_DIR}/handsegConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/handseg)
  # pkg-config files beside the CMake package; the library is static, so Libs carries what it links.
  set(HANDSEG_PC_LIBS "-lopencv_imgcodecs -lopencv_imgproc -lopencv_core")
  if(HANDSEG_HAS_FFTW)
    string(APPEND HANDSEG_PC_LIBS " -lfftw3f")
  endif()
  file(RELATIVE_PATH HANDSEG_PC_TO_PREFIX "${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig"
       "${CMAKE_INSTALL_PREFIX}")
  configure_file(cmake/handseg.pc.in ${PROJECT_BINARY_DIR}/handseg.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/handseg.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
  if(HANDSEG_HAS_OPENNI2)
    configure_file(cmake/handseg-openni2.pc.in ${PROJECT_BINARY_DIR}/handseg-openni2.pc @ONLY)
    install(FILES ${PROJECT_BINARY_DIR}/handseg-openni2.pc DESTINATION
            ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
  endif()
  if(HANDSEG_HAS_FREENECT)
    configure_file(cmake/handseg-freenect.pc.in ${PROJECT_BINARY_DIR}/handseg-freenect.pc @ONLY)
    install(FILES ${PROJECT_BINARY_DIR}/handseg-freenect.pc DESTINATION
            ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
  endif()
  if(TARGET handseg_cli)
    install(TARGETS handseg_cli handseg_images_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endif()
