# libFuzzer target over the spec front door (spec_fuzz.cpp), built only when the compiler is
# clang with -fsanitize=fuzzer (Debian: clang + libclang-rt-14-dev). scripts/sanitize.sh builds
# it in its clang ASan/UBSan build; the default GCC build skips it.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  return()
endif()
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer")
check_cxx_source_compiles("
#include <cstddef>
#include <cstdint>
extern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }"
  VS_HAVE_LIBFUZZER)
unset(CMAKE_REQUIRED_FLAGS)
if(NOT VS_HAVE_LIBFUZZER)
  message(STATUS "clang without libFuzzer (apt-get install libclang-rt-14-dev): no spec fuzzer")
  return()
endif()

# The spec sources are compiled into the fuzzer itself, so that they carry libFuzzer's coverage
# instrumentation whatever flags the core was built with; the linker then takes nothing of
# core/spec/ from the static vs_spec.
file(GLOB VS_SPEC_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/core/spec/*.cpp)
add_executable(vs_spec_fuzz spec_fuzz.cpp ${VS_SPEC_SOURCES})
target_compile_options(vs_spec_fuzz PRIVATE -fsanitize=fuzzer,address,undefined
                       -fno-sanitize-recover=undefined)
target_link_options(vs_spec_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(vs_spec_fuzz PRIVATE vscore)

# The readers of results files (results_fuzz.cpp): episodes.csv, the journal, merge's shard
# reader, vsrun report's and vsrun compare's readers, one target each, with the results, merge,
# comparison and command readers' sources compiled in for coverage. Those sources are compiled
# once for all.
file(GLOB VS_RESULTS_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/core/results/*.cpp)
add_library(vs_results_fuzz_objects OBJECT ${VS_RESULTS_SOURCES}
            ${PROJECT_SOURCE_DIR}/core/sweep/merge.cpp
            ${PROJECT_SOURCE_DIR}/core/compare/paired_comparison.cpp
            ${PROJECT_SOURCE_DIR}/cli/vsrun/folder_readers.cpp
            ${PROJECT_SOURCE_DIR}/cli/vsrun/expect_io.cpp)
target_compile_options(vs_results_fuzz_objects PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                       -fno-sanitize-recover=undefined)
target_include_directories(vs_results_fuzz_objects PRIVATE ${PROJECT_SOURCE_DIR}/cli/vsrun)
target_link_libraries(vs_results_fuzz_objects PRIVATE vscore)
set(VS_READER_FUZZERS episodes journal shard report compare)
foreach(reader IN LISTS VS_READER_FUZZERS)
  list(FIND VS_READER_FUZZERS ${reader} index)
  math(EXPR number "${index} + 1")
  add_executable(vs_${reader}_fuzz results_fuzz.cpp $<TARGET_OBJECTS:vs_results_fuzz_objects>)
  target_compile_definitions(vs_${reader}_fuzz PRIVATE VS_FUZZ_READER=${number})
  target_compile_options(vs_${reader}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined
                         -fno-sanitize-recover=undefined)
  target_link_options(vs_${reader}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_include_directories(vs_${reader}_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/cli/vsrun)
  target_link_libraries(vs_${reader}_fuzz PRIVATE vscore)
endforeach()

# A bounded run of each is part of the tests (VS_FUZZ_SECONDS each, default 30 s).
set(VS_FUZZ_SECONDS 30 CACHE STRING "seconds of the spec fuzzer's run in ctest")
add_test(NAME fuzz_spec COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh
         $<TARGET_FILE:vs_spec_fuzz> ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/fuzz-spec
         ${VS_FUZZ_SECONDS})
set_tests_properties(fuzz_spec PROPERTIES TIMEOUT 120)
foreach(reader IN LISTS VS_READER_FUZZERS)
  add_test(NAME fuzz_${reader} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh
           $<TARGET_FILE:vs_${reader}_fuzz> ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/fuzz-${reader}
           ${VS_FUZZ_SECONDS} ${reader})
  set_tests_properties(fuzz_${reader} PROPERTIES TIMEOUT 120)
endforeach()
