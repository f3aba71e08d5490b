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
  evaluation_report.cpp
  table_io.cpp
)
set_target_properties(handseg_cli PROPERTIES OUTPUT_NAME handseg)
target_link_libraries(handseg_cli PRIVATE handseg::handseg)
target_compile_definitions(handseg_cli PRIVATE HANDSEG_VERSION="${PROJECT_VERSION}")
handseg_warnings(handseg_cli)
