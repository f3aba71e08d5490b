# libFuzzer targets (clang only): the model loader, the table readers, the camera file reader,
# the .oni property reader, frames from raw buffers and from ROS image messages' fields.
# Built with -DHANDSEG_FUZZ=ON; scripts/fuzz.sh runs each for a while on its seed corpus.
foreach(target model_file camera_file oni_recording frame_buffers)
  add_executable(${target}_fuzzer ${target}_fuzzer.cpp)
  target_link_libraries(${target}_fuzzer PRIVATE handseg::handseg)
  target_compile_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
endforeach()
add_executable(table_fuzzer table_fuzzer.cpp ${PROJECT_SOURCE_DIR}/tools/handseg/table_io.cpp)
# table_io bins a streamed .npy table with the engine's BinnedMatrix (src/forest/binned_matrix.hpp).
target_include_directories(table_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/tools/handseg
                           ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(table_fuzzer PRIVATE handseg::handseg)
target_compile_options(table_fuzzer PRIVATE -fsanitize=fuzzer)
target_link_options(table_fuzzer PRIVATE -fsanitize=fuzzer)
add_executable(image_message_fuzzer image_message_fuzzer.cpp
               ${PROJECT_SOURCE_DIR}/ros/src/image_message.cpp)
target_include_directories(image_message_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/ros/src)
target_link_libraries(image_message_fuzzer PRIVATE handseg::handseg)
target_compile_options(image_message_fuzzer PRIVATE -fsanitize=fuzzer)
target_link_options(image_message_fuzzer PRIVATE -fsanitize=fuzzer)
