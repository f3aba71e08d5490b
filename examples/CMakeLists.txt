foreach(example feature_planes train_and_segment segment_folder)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE handseg::handseg)
  handseg_warnings(${example})
endforeach()

if(HANDSEG_BUILD_TESTS)
  # The examples run as tests, so that they keep working.
  set(example_out ${CMAKE_CURRENT_BINARY_DIR}/example_output)
  add_test(NAME example.train_and_segment COMMAND train_and_segment ${example_out} 128)
  add_test(NAME example.segment_folder
           COMMAND segment_folder ${example_out}/model.handseg ${example_out}/training ${example_out}/masks)
  set_tests_properties(example.segment_folder PROPERTIES DEPENDS example.train_and_segment)
  add_test(NAME example.feature_planes
           COMMAND feature_planes ${example_out}/training/session0/frames/000000_color.png
                   ${example_out}/training/session0/frames/000000_depth.png ${example_out}/planes)
  set_tests_properties(example.feature_planes PROPERTIES DEPENDS example.train_and_segment)
endif()
