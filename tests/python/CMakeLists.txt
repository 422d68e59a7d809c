# The vsbench Python package and Python laws through vsrun (pytest, the project's venv).
if(NOT DEFINED VS_PYTHON)
  set(VS_PYTHON ${PROJECT_SOURCE_DIR}/.venv/bin/python)
endif()
if(NOT EXISTS ${VS_PYTHON} OR NOT TARGET vsrun)
  message(STATUS "vsbench Python tests not registered: ${VS_PYTHON} or vsrun missing (./vs setup)")
  return()
endif()
add_test(NAME vsbench_python_tests
         COMMAND ${VS_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(vsbench_python_tests PROPERTIES
  ENVIRONMENT "VSRUN=$<TARGET_FILE:vsrun>;PYTHONPATH=${PROJECT_SOURCE_DIR}/python;VSBENCH_PYTHON=${VS_PYTHON}"
  TIMEOUT 600 LABELS python)
