# libFuzzer targets (clang only): the model loader, the table readers, the camera file reader,
# the .oni property reader.
# Built with -DHANDSEG_FUZZ=ON; scripts/fuzz.sh runs each for a while on its seed corpus.
foreach(target model_file camera_file oni_recording)
  add_executable(${target}_fuzzer ${target}_fuzzer.cpp)
  target_link_libraries(${target}_fuzzer PRIVATE handseg::handseg)
  target_compile_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
endforeach()
add_executable(table_fuzzer table_fuzzer.cpp ${PROJECT_SOURCE_DIR}/tools/handseg/table_io.cpp)
target_include_directories(table_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/tools/handseg)
target_link_libraries(table_fuzzer PRIVATE handseg::handseg)
target_compile_options(table_fuzzer PRIVATE -fsanitize=fuzzer)
target_link_options(table_fuzzer PRIVATE -fsanitize=fuzzer)
