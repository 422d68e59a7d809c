# The vsbench Python package and Python laws through vsrun (pytest, the project's venv).
if(NOT DEFINED VS_PYTHON)
  set(VS_PYTHON ${PROJECT_SOURCE_DIR}/.venv/bin/python)
endif()
# Without the venv the test is still there and fails, saying what is missing (tests/plot too).
if(NOT EXISTS ${VS_PYTHON} OR NOT TARGET vsrun)
  set(_why "vsbench_python_tests: ${VS_PYTHON} or vsrun missing: ./vs setup, then run cmake again")
  message(STATUS "${_why}")
  add_test(NAME vsbench_python_tests COMMAND sh -c "echo \"$0\" >&2; exit 1" "${_why}")
  return()
endif()
add_test(NAME vsbench_python_tests
         COMMAND ${VS_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(vsbench_python_tests PROPERTIES
  ENVIRONMENT "VSRUN=$<TARGET_FILE:vsrun>;PYTHONPATH=${PROJECT_SOURCE_DIR}/python;VSBENCH_PYTHON=${VS_PYTHON}"
  TIMEOUT 600 LABELS python)
