find_package(GTest QUIET)
if(NOT GTest_FOUND)
  message(STATUS
          "handseg: GoogleTest not found (apt-get install libgtest-dev libgmock-dev): the tests "
          "are not built")
  return()
endif()
include(GoogleTest)

add_executable(handseg_tests
  core/atomic_file_test.cpp
  core/frame_buffers_test.cpp
  core/thread_pool_test.cpp
  core/random_test.cpp
  features/color_space_test.cpp
  features/color_rows_test.cpp
  features/gabor_at_pixels_test.cpp
  features/gabor_bank_test.cpp
  features/complex_dft_test.cpp
  features/spectrum_product_test.cpp
  features/depth_difference_test.cpp
  features/depth_probe_table_test.cpp
  features/feature_choice_test.cpp
  features/feature_set_test.cpp
  features/extractor_concept_test.cpp
  features/color_constancy_test.cpp
  features/depth_registration_test.cpp
  features/color_smoothing_test.cpp
  forest/forest_trainer_test.cpp
  forest/importance_test.cpp
  forest/probabilities_test.cpp
  forest/walk_kernel_test.cpp
  forest/early_exit_test.cpp
  io/model_file_test.cpp
  io/dataset_test.cpp
  labeling/nearest_labeling_test.cpp
  labeling/reference_labeling_test.cpp
  segment/roi_test.cpp
  labeling/training_points_test.cpp
  eval/threshold_sweep_test.cpp
  synth/scene_test.cpp
  pipeline/camera_independence_test.cpp
  pipeline/train_and_segment_test.cpp
  pipeline/custom_extractor_test.cpp
  pipeline/frame_changes_test.cpp
  pipeline/color_constancy_model_test.cpp
  pipeline/depth_registration_model_test.cpp
  pipeline/color_smoothing_model_test.cpp
  segment/hand_tracker_test.cpp
  segment/no_depth_anchor_test.cpp
  segment/no_depth_forest_test.cpp
  segment/segmenter_test.cpp
  tools/cli_test.cpp
  tools/cli_first_hour_test.cpp
  tools/camera_cli_test.cpp
  tools/cli_options_test.cpp
  ${PROJECT_SOURCE_DIR}/tools/handseg/option_declarations.cpp
  camera/grabber_test.cpp
  camera/oni_recording_info_test.cpp
)
# the tool's, the engine's private headers (for their tests) and the example's extractors
target_include_directories(handseg_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                           ${PROJECT_SOURCE_DIR}/tools/handseg ${PROJECT_SOURCE_DIR}/src
                           ${PROJECT_SOURCE_DIR}/examples)
target_link_libraries(handseg_tests PRIVATE handseg::handseg GTest::gtest_main)
target_compile_definitions(handseg_tests PRIVATE
  HANDSEG_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
  HANDSEG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HANDSEG_CLI="$<TARGET_FILE:handseg_cli>")
if(TARGET handseg::openni2)
  target_sources(handseg_tests PRIVATE camera/openni2_grabber_test.cpp)
  # The tests also call OpenNI2 directly, to make recordings with one stream missing.
  target_include_directories(handseg_tests SYSTEM PRIVATE ${OPENNI2_INCLUDE_DIR})
  target_link_libraries(handseg_tests PRIVATE handseg::openni2 ${OPENNI2_LIBRARY})
  target_compile_definitions(handseg_tests PRIVATE HANDSEG_HAS_OPENNI2)
endif()
# OpenCV's video reader checks the videos `handseg live --video` writes without it.
find_package(OpenCV QUIET COMPONENTS videoio)
if(OpenCV_videoio_FOUND)
  target_link_libraries(handseg_tests PRIVATE opencv_videoio)
  target_compile_definitions(handseg_tests PRIVATE HANDSEG_TEST_VIDEOIO)
endif()
if(HANDSEG_SANITIZE)
  # a few heavy tests run in optimised builds only
  target_compile_definitions(handseg_tests PRIVATE HANDSEG_SANITIZED)
endif()
handseg_warnings(handseg_tests)
gtest_discover_tests(handseg_tests DISCOVERY_TIMEOUT 60)

# The installed include/ tree is the list in cmake/installed_headers.cmake, and self-contained.
# The scripts that choose the installed models' thresholds.
add_test(NAME scripts.threshold_over_scene_types
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/threshold_over_scene_types_test.sh
                 ${PROJECT_SOURCE_DIR}/scripts/threshold-over-scene-types.sh)

add_test(NAME install.the_small_umbrella_reads_few_headers
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DCXX=${CMAKE_CXX_COMPILER}
                 -DOPENCV_INCLUDE=${OpenCV_INCLUDE_DIRS} -DMAX=9 -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/count_umbrella_headers.cmake)

if(HANDSEG_INSTALL)
  set(component_headers "")
  if(TARGET handseg::openni2)
    list(APPEND component_headers handseg/camera/openni2_grabber.hpp)
  endif()
  if(TARGET handseg::freenect)
    list(APPEND component_headers handseg/camera/freenect_grabber.hpp)
  endif()
  add_test(NAME install.installed_headers_are_the_list
           COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
                   -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/installed-headers
                   -DCXX=${CMAKE_CXX_COMPILER}
                   -DOPENCV_INCLUDE=${OpenCV_INCLUDE_DIRS} "-DEXTRA=${component_headers}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install/check_installed_headers.cmake)
endif()

# The libfreenect grabber, played back through fakenect (Debian's libfreenect-bin) in place of
# libfreenect, so that no Kinect is needed.
if(TARGET handseg::freenect)
  add_executable(handseg_freenect_tests camera/freenect_grabber_test.cpp)
  target_include_directories(handseg_freenect_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(handseg_freenect_tests PRIVATE handseg::freenect handseg::synth
                                             GTest::gtest_main)
  target_compile_definitions(handseg_freenect_tests PRIVATE
                             HANDSEG_CLI="$<TARGET_FILE:handseg_cli>")
  handseg_warnings(handseg_freenect_tests)
  get_filename_component(freenect_dir "${FREENECT_LIBRARY}" DIRECTORY)
  find_file(FAKENECT_LIBRARY libfreenect.so.0.5 PATHS "${freenect_dir}/fakenect" NO_DEFAULT_PATH)
  if(FAKENECT_LIBRARY)
    get_filename_component(fakenect_dir "${FAKENECT_LIBRARY}" DIRECTORY)
    add_test(NAME freenect.fakenect_playback COMMAND handseg_freenect_tests)
    set_tests_properties(freenect.fakenect_playback PROPERTIES
      ENVIRONMENT "LD_LIBRARY_PATH=${fakenect_dir};HANDSEG_UNDER_FAKENECT=1")
  else()
    message(STATUS
            "handseg: fakenect not found (apt-get install libfreenect-bin): the freenect grabber's "
            "playback test is not run")
  endif()
endif()
