// libFuzzer target over the spec front door: YAML text (with optional leading "#set k=v"
// override lines) -> parse_spec_string -> validation -> resolved-spec round trip.
// Any contract violation (spec_fuzz_check.h) aborts, so libFuzzer keeps the input as a crash;
// ASan/UBSan reports and uncaught exceptions do the same.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "spec_fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string problem = vs::fuzz::check_spec_input(text);
  if (!problem.empty()) {
    std::fprintf(stderr, "spec_fuzz: contract violated: %s\n", problem.c_str());
    std::abort();
  }
  return 0;
}
