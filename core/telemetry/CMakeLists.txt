# vs_telemetry: the LCM publisher, and the LCM types generated at build time (never committed).
file(GLOB VS_LCMTYPES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lcmtypes/*.lcm)
# episode_t.lcm is written from lcmtypes/episode_t.lcm.in and the metric table (core/episode/metrics.cmake).
list(APPEND VS_LCMTYPES ${VS_GENERATED_DIR}/lcmtypes/episode_t.lcm)
set(VS_LCM_CPP_DIR ${CMAKE_CURRENT_BINARY_DIR}/lcmgen/cpp)
set(VS_LCM_JAVA_DIR ${CMAKE_CURRENT_BINARY_DIR}/lcmgen/java)
set(VS_LCM_HEADERS)
set(VS_LCM_JAVA)
foreach(lcm_file ${VS_LCMTYPES})
  get_filename_component(type ${lcm_file} NAME_WE)
  add_custom_command(
    OUTPUT ${VS_LCM_CPP_DIR}/vsbench/${type}.hpp
    COMMAND ${LCM_GEN} -x --cpp-hpath ${VS_LCM_CPP_DIR} ${lcm_file}
    DEPENDS ${lcm_file}
    COMMENT "lcm-gen C++ ${type}")
  list(APPEND VS_LCM_HEADERS ${VS_LCM_CPP_DIR}/vsbench/${type}.hpp)
  add_custom_command(
    OUTPUT ${VS_LCM_JAVA_DIR}/vsbench/${type}.java
    COMMAND ${LCM_GEN} -j --jpath ${VS_LCM_JAVA_DIR} ${lcm_file}
    DEPENDS ${lcm_file}
    COMMENT "lcm-gen Java ${type}")
  list(APPEND VS_LCM_JAVA ${VS_LCM_JAVA_DIR}/vsbench/${type}.java)
endforeach()
add_custom_target(vs_lcmtypes_cpp DEPENDS ${VS_LCM_HEADERS})

# Python types for the vsbench package (vsbench.telemetry): generated here, then copied into
# python/vsbench/lcmtypes/ (git-ignored), where the package -- installed editable into .venv by
# ./vs -- imports them as vsbench.lcmtypes.vsbench.<type>. One lcm-gen call for all types, as
# it writes the package's __init__.py.
set(VS_LCM_PY_DIR ${CMAKE_CURRENT_BINARY_DIR}/lcmgen/python)
set(VS_LCM_PY_PACKAGE ${PROJECT_SOURCE_DIR}/python/vsbench/lcmtypes)
set(VS_LCM_PY)
foreach(lcm_file ${VS_LCMTYPES})
  get_filename_component(type ${lcm_file} NAME_WE)
  list(APPEND VS_LCM_PY ${VS_LCM_PY_DIR}/vsbench/lcmtypes/vsbench/${type}.py)
endforeach()
add_custom_command(
  OUTPUT ${VS_LCM_PY} ${VS_LCM_PY_PACKAGE}/vsbench/__init__.py
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${VS_LCM_PY_DIR} ${VS_LCM_PY_PACKAGE}
  COMMAND ${LCM_GEN} --python --ppath ${VS_LCM_PY_DIR} --package-prefix vsbench.lcmtypes ${VS_LCMTYPES}
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${VS_LCM_PY_DIR}/vsbench/lcmtypes ${VS_LCM_PY_PACKAGE}
  DEPENDS ${VS_LCMTYPES}
  COMMENT "lcm-gen Python types -> python/vsbench/lcmtypes")
# The default URL, from the C++ constant (vsbench.telemetry.DEFAULT_URL); after the types, as
# their command empties the folder.
set(VS_SPEC_HEADER ${PROJECT_SOURCE_DIR}/core/spec/spec.h)
add_custom_command(
  OUTPUT ${VS_LCM_PY_PACKAGE}/defaults.py
  COMMAND ${CMAKE_COMMAND} -DHEADER=${VS_SPEC_HEADER} -DOUT=${VS_LCM_PY_PACKAGE}/defaults.py
          -P ${CMAKE_CURRENT_SOURCE_DIR}/python_defaults.cmake
  DEPENDS ${VS_SPEC_HEADER} ${CMAKE_CURRENT_SOURCE_DIR}/python_defaults.cmake
          ${VS_LCM_PY_PACKAGE}/vsbench/__init__.py
  COMMENT "telemetry defaults (core/spec/spec.h) -> python/vsbench/lcmtypes/defaults.py")
add_custom_target(vs_lcmtypes_python ALL DEPENDS ${VS_LCM_PY} ${VS_LCM_PY_PACKAGE}/vsbench/__init__.py
                  ${VS_LCM_PY_PACKAGE}/defaults.py)

# Header-only target for the generated C++ types (vsspy and the tests decode with them).
add_library(vs_lcmtypes INTERFACE)
add_dependencies(vs_lcmtypes vs_lcmtypes_cpp)
target_include_directories(vs_lcmtypes INTERFACE ${VS_LCM_CPP_DIR})
target_link_libraries(vs_lcmtypes INTERFACE PkgConfig::LCM)

# The telemetry module (vs_telemetry, as the modules of core/CMakeLists.txt): above the sweep.
vs_module(telemetry USES sweep LIBS vs_lcmtypes PkgConfig::LCM Threads::Threads)
add_dependencies(vs_telemetry vs_lcmtypes_cpp)
add_dependencies(vs_telemetry_headers vs_lcmtypes_cpp)

# The Java jar lets the stock lcm-spy decode our messages (cli/vs-lcm-spy puts it on the
# classpath). Built with `all` where javac exists.
find_package(Java QUIET COMPONENTS Development)
if(Java_JAVAC_EXECUTABLE AND EXISTS /usr/share/java/lcm.jar)
  include(UseJava)
  set(CMAKE_JAVA_COMPILE_FLAGS -nowarn)
  add_jar(vsbench_lcmtypes_jar SOURCES ${VS_LCM_JAVA} INCLUDE_JARS /usr/share/java/lcm.jar
          OUTPUT_NAME vsbench_lcmtypes)
else()
  message(STATUS "javac or /usr/share/java/lcm.jar not found: no Java types for lcm-spy")
endif()

# The telemetry tests that publish over LCM (in process, and across processes with vsrun and
# vsspy) are their own executable: tests/telemetry/*.cpp -> vs_telemetry_tests.
set(VS_TELEMETRY_TEST_DIR ${PROJECT_SOURCE_DIR}/tests/telemetry)
file(GLOB VS_TELEMETRY_TEST_SOURCES CONFIGURE_DEPENDS ${VS_TELEMETRY_TEST_DIR}/*_test.cpp)
if(VS_TELEMETRY_TEST_SOURCES AND TARGET GTest::gtest_main)
  include(GoogleTest)
  add_executable(vs_telemetry_tests ${VS_TELEMETRY_TEST_SOURCES})
  target_link_libraries(vs_telemetry_tests PRIVATE vs_telemetry vscore GTest::gtest_main)
  find_program(VS_LCM_LOGGER lcm-logger)
  target_compile_definitions(vs_telemetry_tests PRIVATE
    VS_LCM_LOGGER="${VS_LCM_LOGGER}"
    VS_VSSPY="$<TARGET_FILE:vsspy>" VS_VSRUN="$<TARGET_FILE:vsrun>")
  add_dependencies(vs_telemetry_tests vsspy vsrun)  # the cross-process tests run both
  # In-process tests (file:// and memq-free): run anywhere.
  add_test(NAME telemetry.local COMMAND vs_telemetry_tests --gtest_filter=TelemetryLocal.*)
  # Cross-process tests over UDP multicast, in their own network namespace with a loopback
  # multicast route (needs root or unprivileged user namespaces; skipped otherwise).
  add_test(NAME telemetry.multicast
    COMMAND sh ${VS_TELEMETRY_TEST_DIR}/in_netns.sh route $<TARGET_FILE:vs_telemetry_tests>
            --gtest_filter=TelemetryMulticast.*)
  add_test(NAME telemetry.no_route
    COMMAND sh ${VS_TELEMETRY_TEST_DIR}/in_netns.sh noroute $<TARGET_FILE:vs_telemetry_tests>
            --gtest_filter=TelemetryNoRoute.*)
  set_tests_properties(telemetry.multicast telemetry.no_route PROPERTIES SKIP_RETURN_CODE 77)
  # The example Python listener over multicast, with the generated Python types (the venv of
  # ./vs). Without the venv the test is still there and fails, saying what is missing (as
  # tests/plot and tests/python do): a checkout does not pass its tests by running fewer.
  set(VS_TELEMETRY_PYTHON ${PROJECT_SOURCE_DIR}/.venv/bin/python)
  if(EXISTS ${VS_TELEMETRY_PYTHON})
    add_test(NAME telemetry.python_listener
      COMMAND sh ${VS_TELEMETRY_TEST_DIR}/in_netns.sh route sh ${VS_TELEMETRY_TEST_DIR}/python_listener.sh
              ${VS_TELEMETRY_PYTHON} $<TARGET_FILE:vsrun> ${PROJECT_SOURCE_DIR})
    set_tests_properties(telemetry.python_listener PROPERTIES SKIP_RETURN_CODE 77)
  else()
    set(_why "telemetry.python_listener: no ${VS_TELEMETRY_PYTHON}: create the venv (./vs setup, or python3 -m venv .venv && .venv/bin/pip install -r cli/requirements-plot.txt pytest), then run cmake again")
    message(STATUS "${_why}")
    add_test(NAME telemetry.python_listener COMMAND sh -c "echo \"$0\" >&2; exit 1" "${_why}")
  endif()
endif()
