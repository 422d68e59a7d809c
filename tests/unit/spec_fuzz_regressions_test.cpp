// Replays, in the ordinary unit tests (GCC build included), what the spec fuzzer checks
// (tests/fuzz/spec_fuzz_check.h): every input the fuzzer once crashed on
// (tests/fuzz/regressions/) and every spec of the repository (the fuzzer's seeds), each of which
// must parse to a valid spec or clean errors, and a valid one must round-trip through its
// resolved YAML.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../fuzz/spec_fuzz_check.h"

namespace vs {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

std::vector<fs::path> files_under(const fs::path& dir, const std::string& ext) {
  std::vector<fs::path> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && (ext.empty() || e.path().extension() == ext)) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(SpecFuzzRegressions, EveryKeptCrashInputIsHandled) {
  const auto inputs = files_under(fs::path(VS_SOURCE_DIR) / "tests/fuzz/regressions", "");
  ASSERT_FALSE(inputs.empty()) << "no regression inputs found";
  for (const fs::path& p : inputs) EXPECT_EQ(fuzz::check_spec_input(read(p)), "") << p;
}

TEST(SpecFuzzRegressions, EveryRepositorySpecIsHandled) {
  std::vector<fs::path> specs = files_under(fs::path(VS_SOURCE_DIR) / "specs", ".yaml");
  const auto tests = files_under(fs::path(VS_SOURCE_DIR) / "tests", ".yaml");
  specs.insert(specs.end(), tests.begin(), tests.end());
  ASSERT_GE(specs.size(), 9u);
  int valid = 0;
  for (const fs::path& p : specs) {
    const std::string text = read(p);
    EXPECT_EQ(fuzz::check_spec_input(text), "") << p;
    valid += spec::parse_spec_string(text, p.string()).spec.has_value();
  }
  EXPECT_GE(valid, 9) << "the paper and example specs should be valid";
}

// The first crash the fuzzer found: a description with bytes that are not UTF-8 passed the
// reader, and the manifest's JSON dump threw out of vsrun. Now it is a spec error at its key.
TEST(SpecFuzzRegressions, InvalidUtf8IsASpecError) {
  const spec::ParseResult r = spec::parse_spec_string(
      "name: x\ndescription: \"caf\xC3\"\ntask: {kind: optical_axis_rotation, magnitudes: 30}\n"
      "controllers: ibvs\n",
      "t.yaml");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].key_path, "description");
  EXPECT_NE(r.errors[0].message.find("UTF-8"), std::string::npos) << r.errors[0].str();
  EXPECT_EQ(r.errors[0].line, 2);
  // Well-formed multi-byte text is fine and survives the round trip.
  const std::string ok =
      "name: x\ndescription: \"caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80\"\n"
      "task: {kind: optical_axis_rotation, magnitudes: 30}\ncontrollers: ibvs\n";
  EXPECT_EQ(fuzz::check_spec_input(ok), "");
  EXPECT_TRUE(spec::parse_spec_string(ok, "t.yaml").spec.has_value());
  // Overlong, surrogate and truncated sequences are refused.
  for (const char* bad : {"\xC0\xAF", "\xED\xA0\x80", "\xE2\x82", "\xF4\x90\x80\x80"}) {
    const std::string text = std::string("name: x\npaper: \"") + bad +
                             "\"\ntask: {kind: optical_axis_rotation, magnitudes: 30}\n"
                             "controllers: ibvs\n";
    EXPECT_FALSE(spec::parse_spec_string(text, "t.yaml").spec.has_value()) << bad;
  }
}

// A grid too large to expand in memory is a spec error, not an out-of-memory crash.
TEST(SpecFuzzRegressions, AGridTooLargeToExpandIsASpecError) {
  const std::string base =
      "name: x\ntask: {kind: optical_axis_rotation, magnitudes: {from: 0, to: 9999, step: 1}}\n"
      "controllers: [ibvs, hvs]\nnoise: {sigma_px: [0, 1, 2, 3, 4], trials: ";
  // 2 x 10000 x 1 x 5 x 100 = 1e7 episodes: the limit, allowed.
  EXPECT_TRUE(spec::parse_spec_string(base + "100}\n", "t.yaml").spec.has_value());
  const spec::ParseResult r = spec::parse_spec_string(base + "101}\n", "t.yaml");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_NE(r.errors[0].str().find("the grid has 10100000 episodes"), std::string::npos)
      << r.errors[0].str();
}

}  // namespace
}  // namespace vs
