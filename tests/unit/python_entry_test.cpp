// `python:` controller entries as the spec reads and writes them (the class itself is imported
// by vsrun: tests/python/test_python_laws.py).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "spec/spec_yaml.h"
#include "spec_parse_helpers.h"
#include "sweep/sweep.h"

namespace vs {
namespace {

using spec::test::all_errors;

using spec::ControllerEntry;
using spec::ParseResult;

const char* kSpec = R"(name: py
task: {magnitudes: [30]}
controllers:
  - ibvs
  - {name: mine, python: "laws/my_law.py:MyLaw", options: {beta: 0.5, n: 3, on: true, word: x, quoted: "7", none: null, list: [1, two], map: {a: 1}}}
  - {name: other, python: "pkg.mod:Law"}
gains: {auto: false, ibvs: 0.1, mine: 0.2, other: 0.1}
)";

TEST(PythonEntry, ReadsTargetOptionsAndPosition) {
  const ParseResult r = spec::parse_spec_string(kSpec, "py.yaml");
  ASSERT_TRUE(r.spec) << all_errors(r);
  const ControllerEntry& e = r.spec->servo().controllers[1];
  EXPECT_EQ(e.kind, ControllerEntry::Kind::kPython);
  EXPECT_EQ(e.name, "mine");
  EXPECT_EQ(e.python, "laws/my_law.py:MyLaw");
  EXPECT_EQ(e.source_file, "py.yaml");
  EXPECT_EQ(e.source_line, 5);
  EXPECT_EQ(e.source_column, 5);
  // Plain scalars typed as YAML's core schema; a quoted one stays a string.
  EXPECT_EQ(nlohmann::json::parse(e.python_options),
            nlohmann::json::parse(R"({"beta": 0.5, "n": 3, "on": true, "word": "x", "quoted": "7",
                                      "none": null, "list": [1, "two"], "map": {"a": 1}})"));
  EXPECT_EQ(r.spec->servo().controllers[2].python_options, "{}");
  EXPECT_EQ(r.spec->servo().controllers[2].python, "pkg.mod:Law");
  // The sweep leaves the entry for vsrun to bind; the grid has its rows.
  const SweepPlan plan = make_plan(*r.spec);
  EXPECT_FALSE(plan.setup.controllers.at("mine").make);
  EXPECT_EQ(plan.setup.controllers.at("mine").options.gains(0), 0.2);
  EXPECT_EQ(plan.episodes.size(), 3u);
}

TEST(PythonEntry, ResolvedSpecReadsBackTheSame) {
  const ParseResult r = spec::parse_spec_string(kSpec, "py.yaml");
  ASSERT_TRUE(r.spec) << all_errors(r);
  const std::string text = spec::to_yaml_string(*r.spec);
  const ParseResult again = spec::parse_spec_string(text, "resolved.yaml");
  ASSERT_TRUE(again.spec) << all_errors(again) << text;
  EXPECT_EQ(spec::to_yaml_string(*again.spec), text);
  EXPECT_EQ(again.spec->servo().controllers[1].python, "laws/my_law.py:MyLaw");
  EXPECT_EQ(nlohmann::json::parse(again.spec->servo().controllers[1].python_options),
            nlohmann::json::parse(r.spec->servo().controllers[1].python_options));
}

TEST(PythonEntry, BadEntriesNameFileLineAndKey) {
  const ParseResult r = spec::parse_spec_string(R"(name: py
task: {magnitudes: [30]}
controllers:
  - {name: a, python: "laws/my_law.py"}
  - {name: b, python: "x.py:C", options: [1]}
  - {name: c, python: "x.py:C", options: {x: .inf}}
  - {name: d, python: "x.py:C", law: ibvs}
)", "bad.yaml");
  ASSERT_FALSE(r.spec);
  const std::vector<std::string> want = {
      "bad.yaml:4:23: controllers[0].python: 'laws/my_law.py' names no class (expected "
      "\"path/to/file.py:Class\" or \"package.module:Class\")",
      "bad.yaml:5:42: controllers[1].options: wrong type: got a list (expected a map of options)",
      "bad.yaml:6:46: controllers[2].options.x: numbers must be finite (expected a finite number)",
      "bad.yaml:7:23: controllers[3].python: a second law ('law' is already given) (expected one "
      "of law:, plugin:, python:)",
  };
  ASSERT_EQ(r.errors.size(), want.size()) << all_errors(r);
  for (size_t i = 0; i < want.size(); ++i) EXPECT_EQ(r.errors[i].str(), want[i]);
}

}  // namespace
}  // namespace vs
