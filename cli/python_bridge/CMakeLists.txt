# vspython: Python control laws for vsrun (python_law.h), through pybind11's embedded
# interpreter. The interpreter is the system's Python 3 (the .venv's base: the same libpython
# the venv's packages were built for). Only the command line links this; the core does not.
if(NOT DEFINED Python_EXECUTABLE)
  if(EXISTS ${PROJECT_SOURCE_DIR}/.venv/bin/python)
    set(Python_EXECUTABLE ${PROJECT_SOURCE_DIR}/.venv/bin/python)
  elseif(EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
endif()
find_package(Python 3.9 QUIET COMPONENTS Interpreter Development.Embed)
vs_require(Python_FOUND python3-dev "Python 3 headers and libpython (Python laws)")
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG QUIET)
vs_require(pybind11_FOUND pybind11-dev "pybind11 (Python laws)")

add_library(vspython STATIC python_law.cpp)
target_include_directories(vspython PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vspython PUBLIC vscore PRIVATE pybind11::embed)
vs_source_dir_definition(${CMAKE_CURRENT_SOURCE_DIR}/python_law.cpp)
# pybind11 hides its symbols; so does this library's code that holds its objects.
set_target_properties(vspython PROPERTIES CXX_VISIBILITY_PRESET hidden)
