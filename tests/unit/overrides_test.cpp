// vsrun --set (core/spec/overrides.h): key paths read in one pass, `key+=[...]` appends to a
// list, and the errors of an appended element are positioned in its argument.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

#include "spec/spec_yaml.h"
#include "spec_parse_helpers.h"

namespace vs::spec {
namespace {

using test::all_errors;

const char* kSpec = "name: s\ntask: {magnitudes: [30]}\ncontrollers: [ibvs]\n";

// A key of 5 000 segments is read (and refused) in well under a second. Splitting it was cubic
// in its segments (each joined with every later run of them): a key of 1 600 dots took 18.6 s,
// this one would take about 8 minutes.
TEST(SetKeyPaths, LongKeyPathsAreReadInLinearTime) {
  for (const char* segment : {"a.", "2.5d."}) {
    std::string key;
    for (int i = 0; i < 5000; ++i) key += segment;
    key += "x=1";
    const auto t0 = std::chrono::steady_clock::now();
    const ParseResult r = parse_spec_string(kSpec, "s.yaml", {key});
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_FALSE(r.spec);
    EXPECT_FALSE(r.errors.empty());
    EXPECT_LT(s, 2.0) << segment;
  }
}

TEST(SetKeyPaths, DottedNamesAreOneKeyTheLongestFirst) {
  const ParseResult r = parse_spec_string(
      "name: s\ntask: {magnitudes: [30]}\ncontrollers: [ibvs, 2.5d, {name: a.b, law: ibvs}, "
      "{name: a.b.c, law: hvs}]\n",
      "s.yaml", {"gains.2.5d=0.3", "gains.a.b.c=0.2", "gains.a.b=0.1", "gains.ibvs=0.4"});
  ASSERT_TRUE(r.spec) << all_errors(r);
  const auto& g = r.spec->servo().gains.explicit_gains;
  EXPECT_EQ(g.at("2.5d")[0], 0.3);
  EXPECT_EQ(g.at("a.b.c")[0], 0.2);
  EXPECT_EQ(g.at("a.b")[0], 0.1);
  EXPECT_EQ(g.at("ibvs")[0], 0.4);
}

TEST(SetKeyPaths, PlusEqualsAppendsToAList) {
  const ParseResult r = parse_spec_string(
      kSpec, "s.yaml",
      {"controllers+=[{name: x, python: \"laws/x.py:X\", options: {beta: 1}}, hvs]",
       "record+=[{controller: x, magnitude: 30}]", "gains={auto: false, ibvs: 0.1, x: 0.1, hvs: 0.1}"});
  ASSERT_TRUE(r.spec) << all_errors(r);
  const auto& c = r.spec->servo().controllers;
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].name, "ibvs");
  EXPECT_EQ(c[1].name, "x");
  EXPECT_EQ(c[1].python, "laws/x.py:X");
  EXPECT_EQ(c[1].source_file, "--set");  // where the entry is written
  EXPECT_EQ(c[2].name, "hvs");
  ASSERT_EQ(r.spec->servo().record.size(), 1u);
  EXPECT_EQ(r.spec->servo().record[0].controller, std::vector<std::string>{"x"});
}

TEST(SetKeyPaths, AppendErrorsArePositionedInTheArgument) {
  // "controllers+=" is 13 characters: the value starts at column 14, the bad word at 59.
  const ParseResult r = parse_spec_string(
      kSpec, "s.yaml", {"controllers+=[{name: v, law: ibvs, options: {interaction: meen}}]"});
  ASSERT_EQ(r.errors.size(), 1u) << all_errors(r);
  EXPECT_EQ(r.errors[0].str(),
            "--set:1:59: controllers[1].options.interaction: unknown value 'meen', did you mean "
            "'mean'? (expected one of: current, desired, mean)");
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"controllers+=hvs", "--set:1:1: controllers: 'controllers+=' appends a list; the value is "
                           "not one (expected key+=[element, ...], e.g. controllers+=[{name: x, "
                           "python: \"x.py:X\"}])"},
      {"name+=[x]", "--set:1:1: name: cannot append to 'name': it is not a list (expected a "
                    "path naming a list)"},
  };
  for (const auto& [set, want] : bad) {
    const ParseResult b = parse_spec_string(kSpec, "s.yaml", {set});
    ASSERT_EQ(b.errors.size(), 1u) << set << "\n" << all_errors(b);
    EXPECT_EQ(b.errors[0].str(), want);
  }
}

}  // namespace
}  // namespace vs::spec
