# The module graph of docs/ARCHITECTURE.md is held by the build (core/CMakeLists.txt): code that
# links a module reaches that module and the ones below it, and no other. Each probe here is
# compiled, on its own, as code linking one module would be; the test builds them and requires
# the includes the graph allows to compile and the others to fail on the include itself.
function(vs_layering_probe name module)
  add_library(vs_layering_${name} OBJECT EXCLUDE_FROM_ALL ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  target_link_libraries(vs_layering_${name} PRIVATE vs_${module})
endfunction()
vs_layering_probe(results_below results)  # results/, episode/ and what episode links: compiles
vs_layering_probe(results_above results)  # sweep/ (above results): fails
vs_layering_probe(results_beside results) # spec/ (beside results): fails
vs_layering_probe(plant_beside plant)     # control/ (beside plant): fails

add_test(NAME layering
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering.sh ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/logs)
set_tests_properties(layering PROPERTIES TIMEOUT 300)
