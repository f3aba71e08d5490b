# The small umbrella stays small: a file that includes handseg/segment.hpp reads at most
# MAX handseg headers (itself included), so a robot's perception code parses nearly as fast as
# with OpenCV's core alone (docs/performance.md). Fails naming every header it reads.
# cmake -DSOURCE=... -DCXX=... -DOPENCV_INCLUDE=... -DMAX=9 -DWORK=folder
#   -P count_umbrella_headers.cmake
set(unit ${WORK}/umbrella_headers.cpp)
file(WRITE ${unit} "#include <handseg/segment.hpp>\n")
execute_process(COMMAND ${CXX} -std=c++17 -fsyntax-only -H -I${SOURCE}/include -isystem
                ${OPENCV_INCLUDE} ${unit}
                RESULT_VARIABLE compiled ERROR_VARIABLE trace)
if(NOT compiled EQUAL 0)
  message(FATAL_ERROR "handseg/segment.hpp does not compile on its own:\n${trace}")
endif()
# -H writes one line per header read: dots for the depth, then the path.
string(REGEX MATCHALL "include/handseg/[A-Za-z0-9_/]+\\.hpp" read "${trace}")
list(REMOVE_DUPLICATES read)
list(LENGTH read count)
if(count GREATER MAX)
  string(REPLACE ";" "\n  " listed "${read}")
  message(FATAL_ERROR "handseg/segment.hpp reads ${count} handseg headers, more than ${MAX}:\n"
                      "  ${listed}")
endif()
message(STATUS "handseg/segment.hpp reads ${count} handseg headers (at most ${MAX})")
