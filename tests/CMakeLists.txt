include(GoogleTest)
file(GLOB VS_UNIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*_test.cpp)
add_executable(vs_unit_tests ${VS_UNIT_SOURCES})
target_link_libraries(vs_unit_tests PRIVATE vscore GTest::gtest_main)
if(TARGET vs_telemetry)
  target_link_libraries(vs_unit_tests PRIVATE vs_telemetry)  # its LCM-free parts (telemetry_test)
endif()
vs_source_dir_definition(${VS_UNIT_SOURCES})
# The readers of vsrun report and compare and the child processes of vsrun (cli/vsrun/
# folder_readers.h, child_process.h), tested in process.
target_sources(vs_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/cli/vsrun/folder_readers.cpp
               ${PROJECT_SOURCE_DIR}/cli/vsrun/expect_io.cpp
               ${PROJECT_SOURCE_DIR}/cli/vsrun/child_process.cpp)
target_include_directories(vs_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/cli/vsrun)
gtest_discover_tests(vs_unit_tests DISCOVERY_TIMEOUT 60)

# No shell anywhere: every child process is started with an argument vector.
add_test(NAME no_shell COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/no_shell/no_shell.sh
         ${PROJECT_SOURCE_DIR})

# Heap allocations per servo iteration (its own executable: it replaces malloc to count).
add_subdirectory(allocations)

# Spec-driven tests: each tests/specs/*.yaml is run through the real vsrun binary.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/specs/CMakeLists.txt)
  add_subdirectory(specs)
endif()

# The module graph held by the build: includes it allows compile, the others fail.
add_subdirectory(layering)

# Plugins: loader errors and the out-of-tree example (tests/plugins/CMakeLists.txt).
add_subdirectory(plugins)
add_subdirectory(compare)
# vsrun suite, the benchmark cards, and gain tuning that refuses a law it cannot tune.
add_subdirectory(suite)

# libFuzzer target over spec parsing (clang only; see tests/fuzz/CMakeLists.txt).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()

# vsplot (Python) tests; without the project venv a test that fails saying so.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/plot/CMakeLists.txt)
  add_subdirectory(plot)
endif()

# The vsbench Python package and Python laws (pytest); without the venv a test that fails saying so.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/python/CMakeLists.txt)
  add_subdirectory(python)
endif()

# report, compare, merge and slurm on untrusted folders and values: links, FIFOs, devices,
# quotes in names, `L/..`, interrupts, control characters (exit codes of vsrun itself).
add_test(NAME vsrun_untrusted_folders COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report/untrusted_folders.sh
         $<TARGET_FILE:vsrun> ${CMAKE_CURRENT_BINARY_DIR}/untrusted_scratch)
set_tests_properties(vsrun_untrusted_folders PROPERTIES TIMEOUT 120)

# vsrun report: where the report goes and what it says.
add_test(NAME vsrun_report COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report/report.sh
         $<TARGET_FILE:vsrun> ${CMAKE_CURRENT_BINARY_DIR}/report_scratch)

# Noise-free cells run trial 0 once and write it for every trial (core/sweep/sweep.cpp).
add_test(NAME noise_free_trials COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep/noise_free_trials.sh
         $<TARGET_FILE:vsrun> ${CMAKE_CURRENT_BINARY_DIR}/noise_free_scratch)

# One error for a missing, empty or duplicated controllers: key (core/spec/spec_yaml.cpp).
add_test(NAME spec_controllers_once
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/spec_errors/controllers_once.sh
         $<TARGET_FILE:vsrun> ${CMAKE_CURRENT_BINARY_DIR}/controllers_once_scratch)

# Hostile specs: selections of 10^6 values validated in O(n log n) (core/spec/checks.cpp).
add_test(NAME spec_hostile
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/spec_errors/hostile.sh
         $<TARGET_FILE:vsrun> ${CMAKE_CURRENT_BINARY_DIR}/hostile_scratch)

# Hostile specs refused with one error each: the lens' undistortion, degenerate goal images,
# finite ranges, tags, --set aliases, follow-on errors (core/spec/checks.cpp, spec_yaml.cpp).
add_test(NAME spec_hostile_input
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/spec_errors/hostile_input.sh
         $<TARGET_FILE:vsrun> ${CMAKE_CURRENT_BINARY_DIR}/hostile_input_scratch)

# Targets of N points: the new keys' errors (exit 2, file:line:column, nothing written) and the
# homography study on a 16-point grid without controllers: (core/spec/spec_yaml.cpp).
add_test(NAME spec_targets
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/spec_errors/targets.sh
         $<TARGET_FILE:vsrun> ${CMAKE_CURRENT_BINARY_DIR}/targets_scratch)

# Targets of their own points on the puma560 work cell: what its rendered camera cannot image at
# the goal is refused (exit 2, file:line:column, nothing written) (core/spec/checks.cpp).
add_test(NAME spec_arm_targets
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/spec_errors/arm_targets.sh
         $<TARGET_FILE:vsrun> ${CMAKE_CURRENT_BINARY_DIR}/arm_targets_scratch)

# The README's commands, each run as a reader would after `./vs run` (tests/docs/readme_commands.list).
# It runs `./vs run` itself (a build with nothing to do) and so runs alone.
find_package(Python3 COMPONENTS Interpreter)
add_test(NAME readme_commands
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/readme_commands.py
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/readme_scratch)
set_tests_properties(readme_commands PROPERTIES LABELS long RUN_SERIAL TRUE TIMEOUT 1200)
