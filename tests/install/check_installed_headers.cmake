# Installs the build into a fresh prefix and checks its include/ tree: exactly the headers of
# cmake/installed_headers.cmake (and a camera component's header when that component is built),
# and one translation unit including every installed header compiles against the installed
# tree alone, so no installed header includes one that is not installed.
# cmake -DBUILD=... -DSOURCE=... -DPREFIX=... -DCXX=... -DOPENCV_INCLUDE=... -DEXTRA="a.hpp;b.hpp"
#   -P check_installed_headers.cmake
include(${SOURCE}/cmake/installed_headers.cmake)
set(expected ${HANDSEG_INSTALLED_HEADERS} ${EXTRA})
list(SORT expected)
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${PREFIX}
                RESULT_VARIABLE installed OUTPUT_QUIET)
if(NOT installed EQUAL 0)
  message(FATAL_ERROR "cmake --install ${BUILD} --prefix ${PREFIX} failed")
endif()
file(GLOB_RECURSE found RELATIVE ${PREFIX}/include ${PREFIX}/include/*)
list(SORT found)
set(extra_found ${found})
list(REMOVE_ITEM extra_found ${expected})
set(missing ${expected})
list(REMOVE_ITEM missing ${found})
if(extra_found OR missing)
  message(FATAL_ERROR "the installed headers differ from cmake/installed_headers.cmake:\n"
                      "  installed, not listed: ${extra_found}\n  listed, not installed: "
                      "${missing}")
endif()
set(unit ${PREFIX}/all_headers.cpp)
file(WRITE ${unit} "")
foreach(h IN LISTS found)
  file(APPEND ${unit} "#include <${h}>\n")
endforeach()
execute_process(COMMAND ${CXX} -std=c++17 -fsyntax-only -I${PREFIX}/include -isystem
                ${OPENCV_INCLUDE} ${unit}
                RESULT_VARIABLE compiled ERROR_VARIABLE errors)
if(NOT compiled EQUAL 0)
  message(FATAL_ERROR
          "the installed headers do not compile against the installed tree alone:\n${errors}")
endif()
list(LENGTH found count)
message(STATUS
        "${count} installed headers, as listed; together they compile against the installed tree")
