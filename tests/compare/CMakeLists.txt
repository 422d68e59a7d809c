add_test(NAME compare_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compare_cli.sh $<TARGET_FILE:vsrun>)
