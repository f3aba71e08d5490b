add_executable(feature_planes feature_planes.cpp)
target_link_libraries(feature_planes PRIVATE handseg::handseg)
handseg_warnings(feature_planes)
