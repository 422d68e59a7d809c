# The vsbench package's view of the results contract, python/vsbench/_contract.py (git-ignored):
# vsrun's version, the manifest's format version and required keys, the outcome words and the metrics' types,
# written by contract_gen from the C++ that writes and reads the results, so that the package and
# vsplot hold none of them themselves. Rewritten whenever contract_gen is relinked.
add_executable(vs_contract_gen contract_gen.cpp)
target_link_libraries(vs_contract_gen PRIVATE vs_results)
# VERSION: the version vsrun writes into manifest.json (vscore's VS_VERSION, the project's).
target_compile_definitions(vs_contract_gen PRIVATE VS_VERSION="${PROJECT_VERSION}")
set(VS_PY_CONTRACT ${CMAKE_CURRENT_SOURCE_DIR}/vsbench/_contract.py)
add_custom_command(
  OUTPUT ${VS_PY_CONTRACT}
  COMMAND vs_contract_gen ${VS_PY_CONTRACT}
  DEPENDS vs_contract_gen
  COMMENT "results contract (manifest, outcomes, metrics) -> python/vsbench/_contract.py")
add_custom_target(vs_python_contract ALL DEPENDS ${VS_PY_CONTRACT})
# vsrun draws a run's figures with vsplot, which reads the contract from the package.
if(TARGET vsrun)
  add_dependencies(vsrun vs_python_contract)
endif()
