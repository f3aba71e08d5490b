add_executable(handseg_cli
  main.cpp
  command_features.cpp
  command_forest.cpp
  command_inspect.cpp
  command_generate.cpp
  command_label.cpp
  command_train.cpp
  command_segment.cpp
  command_evaluate.cpp
  command_demo.cpp
  command_experiment.cpp
  command_live.cpp
  command_capture.cpp
  frame_source.cpp
  evaluation_report.cpp
  table_io.cpp
)
set_target_properties(handseg_cli PROPERTIES OUTPUT_NAME handseg)
target_link_libraries(handseg_cli PRIVATE handseg::handseg)
target_compile_definitions(handseg_cli PRIVATE HANDSEG_VERSION="${PROJECT_VERSION}")
if(TARGET handseg::openni2)
  target_link_libraries(handseg_cli PRIVATE handseg::openni2)
  target_compile_definitions(handseg_cli PRIVATE HANDSEG_HAS_OPENNI2)
endif()
# A window for `handseg live` and video files, where OpenCV has them (the library needs neither).
find_package(OpenCV QUIET COMPONENTS highgui videoio)
if(OpenCV_highgui_FOUND)
  target_link_libraries(handseg_cli PRIVATE opencv_highgui)
  target_compile_definitions(handseg_cli PRIVATE HANDSEG_HAS_HIGHGUI)
endif()
if(OpenCV_videoio_FOUND)
  target_link_libraries(handseg_cli PRIVATE opencv_videoio)
  target_compile_definitions(handseg_cli PRIVATE HANDSEG_HAS_VIDEOIO)
endif()
handseg_warnings(handseg_cli)
