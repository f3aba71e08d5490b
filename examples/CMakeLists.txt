# Each example links the component it needs (docs/components.md): segmenting and reading frames
# is handseg::runtime; generating scenes and training is the whole library.
foreach(example feature_planes compose_features segment_folder time_segmenter)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE handseg::runtime)
  handseg_warnings(${example})
endforeach()
foreach(example train_and_segment custom_features)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE handseg::handseg)
  handseg_warnings(${example})
endforeach()
# The same program unoptimised, as robot code built in Debug would be (docs/performance.md).
add_executable(time_segmenter_O0 time_segmenter.cpp)
target_link_libraries(time_segmenter_O0 PRIVATE handseg::runtime)
target_compile_options(time_segmenter_O0 PRIVATE -O0)
handseg_warnings(time_segmenter_O0)

if(HANDSEG_BUILD_TESTS)
  # The examples run as tests, so that they keep working.
  set(example_out ${CMAKE_CURRENT_BINARY_DIR}/example_output)
  add_test(NAME example.train_and_segment COMMAND train_and_segment ${example_out} 128)
  add_test(NAME example.custom_features COMMAND custom_features ${example_out}/custom 128)
  add_test(NAME example.segment_folder
           COMMAND segment_folder ${example_out}/model.handseg ${example_out}/training
             ${example_out}/masks)
  set_tests_properties(example.segment_folder PROPERTIES DEPENDS example.train_and_segment)
  add_test(NAME example.feature_planes
           COMMAND feature_planes ${example_out}/training/session0/frames/000000_color.png
                   ${example_out}/training/session0/frames/000000_depth.png ${example_out}/planes)
  set_tests_properties(example.feature_planes PROPERTIES DEPENDS example.train_and_segment)
  add_test(NAME example.compose_features
           COMMAND compose_features ${example_out}/training/session0/frames/000000_color.png
                   ${example_out}/training/session0/frames/000000_depth.png ${example_out}/composed)
  set_tests_properties(example.compose_features PROPERTIES DEPENDS example.train_and_segment
                       PASS_REGULAR_EXPRESSION "187 features \\(12 of them the extractors'\\)")
  foreach(build time_segmenter time_segmenter_O0)
    add_test(NAME example.${build}
             COMMAND ${build} ${example_out}/training/session0/frames/000000_color.png
                     ${example_out}/training/session0/frames/000000_depth.png 525 2)
    set_tests_properties(example.${build} PROPERTIES DEPENDS example.train_and_segment)
  endforeach()
endif()
