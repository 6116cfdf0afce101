# The Python package `taut`: the pybind11 extension `taut._taut` and the files beside it
# (python/taut/: __init__.py, the type stubs, py.typed), laid out in build/python/taut so that
# PYTHONPATH=build/python imports the build tree. `pip install .` (pyproject.toml, setup.py)
# builds this same target and packages the same files.
set(TAUT_PY_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/taut)
pybind11_add_module(taut_python taut_module.cpp)
set_target_properties(taut_python PROPERTIES OUTPUT_NAME _taut
  LIBRARY_OUTPUT_DIRECTORY ${TAUT_PY_PACKAGE_DIR})
target_link_libraries(taut_python PRIVATE taut)
target_compile_definitions(taut_python PRIVATE TAUT_VERSION="${PROJECT_VERSION}")
foreach(file __init__.py __init__.pyi py.typed)
  configure_file(taut/${file} ${TAUT_PY_PACKAGE_DIR}/${file} COPYONLY)
endforeach()

if(TAUT_BUILD_TESTS)
  add_test(NAME python_tests
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES TIMEOUT 600 ENVIRONMENT
    "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};TAUT_CLI=$<TARGET_FILE:taut_cli>;TAUT_TEST_MAPS=${PROJECT_SOURCE_DIR}/tests/maps;TAUT_DATA_DIR=${PROJECT_SOURCE_DIR}/data;TAUT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  # The examples must keep working too.
  add_test(NAME python_example
    COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/paths.py)
  set_tests_properties(python_example PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}")
  add_test(NAME python_example_ros_metres
    COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/ros_metres.py)
  set_tests_properties(python_example_ros_metres PROPERTIES ENVIRONMENT
    "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}")
endif()
