# vsplot tests (pytest) run with the project's virtual environment; the C++ tests never need
# Python. VS_PYTHON is the venv's python (defined by the top level; default below). The real
# vsrun of this build is passed in, so the test that makes a results folder with it runs.
if(NOT DEFINED VS_PYTHON)
  set(VS_PYTHON ${PROJECT_SOURCE_DIR}/.venv/bin/python)
endif()
# Without the venv the test is still there and fails, saying what is missing: a checkout does not
# pass its tests by running fewer of them.
if(NOT EXISTS ${VS_PYTHON})
  set(_why "vsplot_tests: no ${VS_PYTHON}: create the venv (./vs setup, or python3 -m venv .venv && .venv/bin/pip install -r cli/requirements-plot.txt pytest), then run cmake again")
  message(STATUS "${_why}")
  add_test(NAME vsplot_tests COMMAND sh -c "echo \"$0\" >&2; exit 1" "${_why}")
  return()
endif()
add_test(NAME vsplot_tests COMMAND ${VS_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set(_vsplot_env "MPLBACKEND=Agg")
if(TARGET vsrun)
  list(APPEND _vsplot_env "VSRUN=$<TARGET_FILE:vsrun>")
endif()
set_tests_properties(vsplot_tests PROPERTIES ENVIRONMENT "${_vsplot_env}" TIMEOUT 900 LABELS python)

# The notebook of examples/notebooks, executed as a reader runs it (its own kernel, this build's
# vsrun): it must run and leave a figure and an animation in its outputs.
add_test(NAME notebook_benchmark_your_law
         COMMAND ${VS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_notebook.py
                 ${PROJECT_SOURCE_DIR}/examples/notebooks/benchmark_your_law.ipynb
                 ${CMAKE_CURRENT_BINARY_DIR}/notebook_scratch)
set_tests_properties(notebook_benchmark_your_law PROPERTIES ENVIRONMENT "${_vsplot_env}"
                     TIMEOUT 900 LABELS "python;long")
