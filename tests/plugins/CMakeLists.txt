# Plugins: the loader's errors (libraries built here), and the example plugin built OUT OF
# TREE against the installed package and run through vsrun (examples/cpp_plugin).
foreach(kind still wrong_abi no_entry)
  add_library(vs_test_plugin_${kind} MODULE test_plugins.cpp)
  target_include_directories(vs_test_plugin_${kind} PRIVATE ${PROJECT_SOURCE_DIR}/core)
  target_link_libraries(vs_test_plugin_${kind} PRIVATE Eigen3::Eigen)
  set_target_properties(vs_test_plugin_${kind} PROPERTIES CXX_VISIBILITY_PRESET hidden)
endforeach()
target_compile_definitions(vs_test_plugin_wrong_abi PRIVATE VS_TEST_PLUGIN_WRONG_ABI)
target_compile_definitions(vs_test_plugin_no_entry PRIVATE VS_TEST_PLUGIN_NO_ENTRY)

add_test(NAME plugin_errors
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plugin_errors.sh $<TARGET_FILE:vsrun>
          $<TARGET_FILE:vs_test_plugin_still> $<TARGET_FILE:vs_test_plugin_wrong_abi>
          $<TARGET_FILE:vs_test_plugin_no_entry>)
add_test(NAME plugin_example_out_of_tree
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plugin_example.sh ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR} ${CMAKE_COMMAND})
