# vsrun suite and the benchmark cards (cli/vsrun/suite*.cpp, card*.cpp, cli/vsplot_lib/card.py),
# and gain tuning's refusal of a law it cannot tune (core/sweep/gain_tuning.h).
set(VS_SUITE_TESTS ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME suite_errors
  COMMAND bash ${VS_SUITE_TESTS}/suite_errors.sh $<TARGET_FILE:vsrun> ${PROJECT_SOURCE_DIR}
          ${CMAKE_BINARY_DIR}/suite-test-errors)
add_test(NAME gain_tuning_cli
  COMMAND bash ${VS_SUITE_TESTS}/gain_tuning_cli.sh $<TARGET_FILE:vsrun> ${PROJECT_SOURCE_DIR}
          ${CMAKE_BINARY_DIR}/suite-test-gain-tuning)
add_test(NAME suite_quick_cards
  COMMAND bash ${VS_SUITE_TESTS}/suite_quick.sh $<TARGET_FILE:vsrun> ${PROJECT_SOURCE_DIR}
          ${CMAKE_BINARY_DIR}/suite-test-quick)
set_tests_properties(suite_quick_cards PROPERTIES LABELS long TIMEOUT 1500)
