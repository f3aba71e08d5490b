add_executable(handseg_benchmarks main.cpp features_benchmark.cpp forest_benchmark.cpp
               frame_benchmark.cpp
                                  real_frame_benchmark.cpp)
target_link_libraries(handseg_benchmarks PRIVATE handseg::handseg benchmark::benchmark opencv_ml)
# the DFT benchmark times the engine's transform
target_include_directories(handseg_benchmarks PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(handseg_benchmarks PRIVATE
                           HANDSEG_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
handseg_warnings(handseg_benchmarks)

add_executable(make_benchmark_table make_table.cpp)
target_link_libraries(make_benchmark_table PRIVATE handseg::handseg)
handseg_warnings(make_benchmark_table)
