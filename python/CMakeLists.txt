# The Python module `handseg` (docs/python.md): the compiled `handseg._handseg` and the pure
# Python package around it (the scikit-learn estimator), for Debian's python3.
# pybind11 and Debian's python3 are found by the top-level CMakeLists.txt.
set(HANDSEG_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/handseg)
pybind11_add_module(handseg_python NO_EXTRAS src/module.cpp src/frames.cpp src/models.cpp
                    src/forest.cpp)
set_target_properties(handseg_python PROPERTIES OUTPUT_NAME _handseg
                      LIBRARY_OUTPUT_DIRECTORY ${HANDSEG_PYTHON_PACKAGE_DIR})
target_link_libraries(handseg_python PRIVATE handseg::handseg)
handseg_warnings(handseg_python)

# The pure Python files beside the module, so that the build folder's python/ is importable.
set(HANDSEG_PYTHON_SOURCES handseg/__init__.py handseg/sklearn.py)
foreach(file ${HANDSEG_PYTHON_SOURCES})
  configure_file(${file} ${PROJECT_BINARY_DIR}/python/${file} COPYONLY)
endforeach()

# Where Debian's python3 looks: /usr/lib/python3/dist-packages for the system prefix,
# PREFIX/lib/python3.X/dist-packages otherwise (/usr/local's is on its sys.path).
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(default_dir lib/python3/dist-packages)
else()
  set(default_dir lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages)
endif()
set(HANDSEG_PYTHON_INSTALL_DIR ${default_dir} CACHE STRING
    "Where the handseg Python package is installed, under the prefix")
if(HANDSEG_INSTALL)
  install(TARGETS handseg_python LIBRARY DESTINATION ${HANDSEG_PYTHON_INSTALL_DIR}/handseg)
  install(FILES ${HANDSEG_PYTHON_SOURCES} DESTINATION ${HANDSEG_PYTHON_INSTALL_DIR}/handseg)
endif()

if(HANDSEG_BUILD_TESTS)
  add_test(NAME python COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
           ${PROJECT_SOURCE_DIR}/tests/python)
  set_tests_properties(python PROPERTIES ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;HANDSEG_CLI=$<TARGET_FILE:handseg_cli>")
endif()
