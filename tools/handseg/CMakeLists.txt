# Every command (docs/cli.md): `handseg-images`.
add_executable(handseg_images_cli
  main.cpp
  command_features.cpp
  command_forest.cpp
  command_inspect.cpp
  command_generate.cpp
  command_label.cpp
  command_train.cpp
  command_register.cpp
  command_segment.cpp
  command_evaluate.cpp
  command_demo.cpp
  command_experiment.cpp
  command_live.cpp
  command_capture.cpp
  option_declarations.cpp
  frame_source.cpp
  evaluation_report.cpp
  table_io.cpp
  mjpeg_avi_writer.cpp
)
set_target_properties(handseg_images_cli PROPERTIES OUTPUT_NAME handseg-images)
target_link_libraries(handseg_images_cli PRIVATE handseg::handseg)
target_compile_definitions(handseg_images_cli PRIVATE HANDSEG_VERSION="${PROJECT_VERSION}")
if(TARGET handseg::openni2)
  target_link_libraries(handseg_images_cli PRIVATE handseg::openni2)
  target_compile_definitions(handseg_images_cli PRIVATE HANDSEG_HAS_OPENNI2)
endif()
if(TARGET handseg::freenect)
  target_link_libraries(handseg_images_cli PRIVATE handseg::freenect)
  target_compile_definitions(handseg_images_cli PRIVATE HANDSEG_HAS_FREENECT)
endif()
# A window for `handseg live`, where OpenCV has one (the library needs none). Videos are written
# without OpenCV's videoio (mjpeg_avi_writer.hpp): it would load 101 more libraries at every start.
find_package(OpenCV QUIET COMPONENTS highgui)
if(OpenCV_highgui_FOUND)
  target_link_libraries(handseg_images_cli PRIVATE opencv_highgui)
  target_compile_definitions(handseg_images_cli PRIVATE HANDSEG_HAS_HIGHGUI)
endif()
handseg_warnings(handseg_images_cli)

# `handseg`: the commands on tables and model files itself, the others by starting
# handseg-images beside it. --as-needed leaves out the libraries its code does not call
# (imgcodecs above all), which is what makes its start fast.
add_executable(handseg_cli main.cpp command_forest.cpp command_inspect.cpp table_io.cpp
               option_declarations.cpp)
set_target_properties(handseg_cli PROPERTIES OUTPUT_NAME handseg)
target_link_libraries(handseg_cli PRIVATE handseg::handseg)
target_link_options(handseg_cli PRIVATE LINKER:--as-needed)
target_compile_definitions(handseg_cli PRIVATE HANDSEG_VERSION="${PROJECT_VERSION}"
                           HANDSEG_IMAGE_TOOL="$<TARGET_FILE_NAME:handseg_images_cli>")
add_dependencies(handseg_cli handseg_images_cli)
handseg_warnings(handseg_cli)
# `handseg forest train` bins a .npy table as it streams it (table_io.cpp), with the engine's
# BinnedMatrix (src/forest/binned_matrix.hpp), which is not installed; both programs hold it.
foreach(program handseg_images_cli handseg_cli)
  target_include_directories(${program} PRIVATE ${PROJECT_SOURCE_DIR}/src)
endforeach()
