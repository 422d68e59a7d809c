# Spec-driven regression tests: every tests/specs/*.yaml runs through the real vsrun binary.
# A spec's `expect:` failing makes vsrun exit 3, which fails the test. When
# <spec>.expected.csv exists, the run's summary.csv is compared with it within the tolerances
# written in that file.
add_executable(vs_compare_table compare_table.cpp)

file(GLOB VS_TEST_SPECS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.yaml)
set(VS_SPEC_OUT ${CMAKE_BINARY_DIR}/spec-test-results)
foreach(spec ${VS_TEST_SPECS})
  get_filename_component(stem ${spec} NAME_WE)
  add_test(NAME spec_${stem}
    COMMAND $<TARGET_FILE:vsrun> ${spec} --out ${VS_SPEC_OUT} --force --no-plots --quiet --threads 2)
  set_tests_properties(spec_${stem} PROPERTIES FIXTURES_SETUP spec_${stem}_ran TIMEOUT 600)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stem}.expected.csv)
    add_test(NAME spec_${stem}_table
      COMMAND vs_compare_table ${CMAKE_CURRENT_SOURCE_DIR}/${stem}.expected.csv
              ${VS_SPEC_OUT}/${stem}/summary.csv)
    set_tests_properties(spec_${stem}_table PROPERTIES FIXTURES_REQUIRED spec_${stem}_ran)
  endif()
endforeach()

# The example of the servo loop on a target of N points (a 3 x 3 grid, random poses, a lens):
# its expect: entries hold (vsrun exits 3 otherwise).
add_test(NAME spec_example_random_pose_grid
  COMMAND $<TARGET_FILE:vsrun> ${PROJECT_SOURCE_DIR}/specs/examples/random_pose_grid.yaml
          --out ${VS_SPEC_OUT} --force --no-plots --quiet --no-telemetry --threads 2)
set_tests_properties(spec_example_random_pose_grid PROPERTIES TIMEOUT 300)

# CLI behaviour: exit codes and error messages of vsrun itself (each script sources
# cli/lib.bash for its checks).
file(GLOB VS_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(t ${VS_CLI_TESTS})
  get_filename_component(stem ${t} NAME_WE)
  add_test(NAME cli_${stem} COMMAND bash ${t} $<TARGET_FILE:vsrun> ${CMAKE_CURRENT_SOURCE_DIR}
           ${CMAKE_BINARY_DIR}/cli-test-${stem})
endforeach()
# The Slurm end-to-end test exits 77 with the reason when Slurm cannot run on this machine.
if(TEST cli_slurm_e2e)
  set_tests_properties(cli_slurm_e2e PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

# Results digest: every paper spec on a reduced grid, its episode table (but wall times) compared
# with tests/specs/results_unchanged.sha256. Regenerate on purpose only:
#   tests/specs/results_unchanged.sh build/cli/vsrun . /tmp/digest --update
add_test(NAME results_unchanged
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/results_unchanged.sh $<TARGET_FILE:vsrun>
          ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/results-unchanged)
set_tests_properties(results_unchanged PROPERTIES TIMEOUT 300)

# Gains tuned once per vsrun: specs run together reuse tuned gains and give what each gives alone.
add_test(NAME gains_tuned_once
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gains_tuned_once.sh $<TARGET_FILE:vsrun>
          ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/gains-tuned-once)
set_tests_properties(gains_tuned_once PROPERTIES TIMEOUT 300)

# The comparison of expected tables can fail (and refuses a file that could compare nothing).
add_test(NAME compare_table_checks
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare_table_checks.sh $<TARGET_FILE:vs_compare_table>
          ${CMAKE_BINARY_DIR}/compare-table-checks)
