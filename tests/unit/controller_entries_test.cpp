// Named controller entries: {name, law, options} variants beside registered names, each law's
// options checked by its own IsValid in the validator and the factory, and variants in one
// sweep giving the rows of separate runs.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "control/controller.h"
#include "results/tables.h"
#include "spec/spec_yaml.h"
#include "spec_parse_helpers.h"
#include "sweep/sweep.h"

namespace vs {
namespace {

using spec::test::all_errors;

using spec::ControllerEntry;
using spec::ParseResult;

const std::string kBadDir = std::string(VS_SOURCE_DIR) + "/tests/unit/spec_bad/";

const char* kVariants = R"(name: variants
task: {magnitudes: [30, 90]}
controllers:
  - ibvs
  - {name: ibvs_desired, law: ibvs, options: {interaction: desired}}
  - hvs
  - {name: hvs_refined, law: hvs, options: {homography: refined}}
depth: [true, goal]
noise: {sigma_px: [0, 0.5], trials: 2}
options: {first_normal: goal_normal}
gains: {auto: false, ibvs: 0.1, ibvs_desired: 0.1, hvs: 0.1, hvs_refined: 0.1}
record: [{controller: ibvs_desired, magnitude: 30}]
expect:
  - {id: d, where: {controller: ibvs_desired}, success_rate: {min: 0}}
)";

TEST(ControllerEntries, NamedVariantsReadOverTheSpecWideOptions) {
  const ParseResult r = spec::parse_spec_string(kVariants, "v.yaml");
  ASSERT_TRUE(r.spec) << all_errors(r);
  const auto& c = r.spec->servo().controllers;
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(r.spec->servo().controller_names(),
            (std::vector<std::string>{"ibvs", "ibvs_desired", "hvs", "hvs_refined"}));
  EXPECT_TRUE(c[0].is_plain());
  EXPECT_EQ(c[1].law, "ibvs");
  EXPECT_EQ(c[1].options.interaction, "desired");
  EXPECT_EQ(c[1].own_options, (std::vector<std::string>{"interaction"}));
  EXPECT_EQ(c[0].options.interaction, "current");
  // Spec-wide options reach every entry; an entry's own override them for it alone.
  EXPECT_EQ(c[2].options.first_normal, "goal_normal");
  EXPECT_EQ(c[2].options.homography, "linear");
  EXPECT_EQ(c[3].options.first_normal, "goal_normal");
  EXPECT_EQ(c[3].options.homography, "refined");
  // Where the entry is written, for errors found when its law is loaded.
  EXPECT_EQ(c[1].source_file, "v.yaml");
  EXPECT_EQ(c[1].source_line, 5);
  EXPECT_EQ(c[1].source_column, 5);
}

TEST(ControllerEntries, TheResolvedSpecReadsBackEqual) {
  const ParseResult r = spec::parse_spec_string(kVariants, "v.yaml");
  ASSERT_TRUE(r.spec) << all_errors(r);
  const std::string yaml = spec::to_yaml_string(*r.spec);
  // Registered names stay plain names; variants keep only their own options.
  EXPECT_NE(yaml.find("- ibvs\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("options:\n      interaction: desired"), std::string::npos) << yaml;
  const ParseResult back = spec::parse_spec_string(yaml, "resolved.yaml");
  ASSERT_TRUE(back.spec) << all_errors(back) << yaml;
  EXPECT_EQ(spec::to_yaml_string(*back.spec), yaml);
  EXPECT_EQ(back.spec->servo().controllers[3].options.homography, "refined");
  EXPECT_EQ(back.spec->servo().controllers[2].options.homography, "linear");
}

TEST(ControllerEntries, SetSeesTheEntryNames) {
  const ParseResult r = spec::parse_spec_string(
      kVariants, "v.yaml",
      {"gains.ibvs_desired=0.3", "controllers[3].options.homography=opencv"});
  ASSERT_TRUE(r.spec) << all_errors(r);
  EXPECT_EQ(r.spec->servo().gains.explicit_gains.at("ibvs_desired")[0], 0.3);
  EXPECT_EQ(r.spec->servo().controllers[3].options.homography, "opencv");
  const ParseResult bad =
      spec::parse_spec_string(kVariants, "v.yaml", {"controllers[1].options.interaction=meen"});
  ASSERT_EQ(bad.errors.size(), 1u) << all_errors(bad);
  EXPECT_EQ(bad.errors[0].str(),
            "--set:1:36: controllers[1].options.interaction: unknown value 'meen', did you mean "
            "'mean'? (expected one of: current, desired, mean)");
}

TEST(ControllerEntries, SelectorsNameEntries) {
  const ParseResult r = spec::parse_spec_string(kVariants, "v.yaml",
                                                {"record[0].controller=ibvs_desird"});
  ASSERT_EQ(r.errors.size(), 1u) << all_errors(r);
  EXPECT_EQ(r.errors[0].str(),
            "--set:1:22: record[0].controller: controller 'ibvs_desird' is not in controllers, "
            "did you mean 'ibvs_desired'? (expected one of: ibvs, ibvs_desired, hvs, "
            "hvs_refined)");
}

TEST(ControllerEntries, SpecErrorsHaveFileLineColumn) {
  const std::string path = kBadDir + "controller_entries.yaml";
  const ParseResult r = spec::parse_spec_file(path);
  EXPECT_FALSE(r.spec);
  const std::vector<std::string> want = {
      path + ":5:12: controllers[1].name: duplicate controller name 'ibvs' (expected each name "
             "once (a variant of a law: {name, law, options}))",
      path + ":6:21: controllers[2].law: unknown law 'ibsv', did you mean 'ibvs'? (expected "
             "one of: ibvs, hvs, 2.5d, kd, pcsh)",
      path + ":7:50: controllers[3].options.interaction: unknown value 'middle' (expected one "
             "of: current, desired, mean)",
      path + ":8:37: controllers[4].options.homography: law ibvs has no option 'homography' "
             "(expected one of: interaction)",
      path + ":9:51: controllers[5].options.angle_points: the two points are the same "
             "(expected two different points in 0..63)",
      path + ":10:5: controllers[6]: the entry names no law (expected law: one of ibvs, hvs, "
             "2.5d, kd, pcsh, plugin: path, or python: \"file.py:Class\")",
      path + ":11:34: controllers[7].plugin: a second law ('law' is already given) (expected "
             "one of law:, plugin:, python:)",
  };
  ASSERT_EQ(r.errors.size(), want.size()) << all_errors(r);
  for (size_t i = 0; i < want.size(); ++i) EXPECT_EQ(r.errors[i].str(), want[i]);
}

TEST(ControllerEntries, EachBadEntryIsOneError) {
  const ParseResult r = spec::parse_spec_string(
      "name: e\ntask: {magnitudes: [30]}\ncontrollers:\n  - {name: x, law: ibvs, options:}\n"
      "  - {name: y, plugin: a.so, options: [1]}\n  - [ibvs]\n",
      "e.yaml");
  const std::vector<std::string> want = {
      "e.yaml:4:26: controllers[0].options: no value",
      "e.yaml:5:38: controllers[1].options: wrong type: got a list (expected a map of option "
      "names to numbers)",
      "e.yaml:6:5: controllers[2]: wrong type: got a list (expected a registered law's name, "
      "{name, law, options}, {name, plugin, options} or {name, python, options})"};
  ASSERT_EQ(r.errors.size(), want.size()) << all_errors(r);
  for (size_t i = 0; i < want.size(); ++i) EXPECT_EQ(r.errors[i].str(), want[i]);
}

TEST(ControllerEntries, OptionsIsValidGuardsTheFactory) {
  ControllerOptions o;
  std::string why;
  EXPECT_TRUE(o.IbvsOptions::IsValid(&why));
  o.interaction = "middle";
  EXPECT_FALSE(o.IbvsOptions::IsValid(&why));
  EXPECT_EQ(why, "interaction: unknown value 'middle' (expected one of: current, desired, mean)");
  // The factory asks the same IsValid: no silent fallback to "current", no unexplained nullptr.
  EXPECT_EQ(make_controller("ibvs", o, &why), nullptr);
  EXPECT_EQ(why, "ibvs: interaction: unknown value 'middle' (expected one of: current, desired, "
                 "mean)");
  // Options of other laws do not concern ibvs.
  o = ControllerOptions();
  o.homography = "ransac";
  EXPECT_NE(make_controller("ibvs", o, &why), nullptr);
  EXPECT_EQ(make_controller("kd", o, &why), nullptr);
  EXPECT_EQ(why, "kd: homography: unknown value 'ransac' (expected one of: linear, refined, "
                 "refined_transfer, opencv)");
  o = ControllerOptions();
  o.reference_point = kMaxTargetPoints;
  EXPECT_EQ(make_controller("2.5d", o, &why), nullptr);
  EXPECT_EQ(why, "2.5d: reference_point: 64 is out of range (expected an integer in 0..63)");
  EXPECT_EQ(make_controller("ibsv", ControllerOptions(), &why), nullptr);
  EXPECT_EQ(why, "'ibsv' is not a registered law");
  EXPECT_EQ(controller_option_keys("2.5d"),
            (std::vector<std::string>{"homography", "first_normal", "homography_solver",
                                      "reference_point", "constant_depth"}));
  o = ControllerOptions();
  o.homography_solver = "fast";
  EXPECT_EQ(make_controller("hvs", o, &why), nullptr);
  EXPECT_EQ(why, "hvs: homography_solver: unknown value 'fast' (expected one of: reference, "
                 "closed_form)");
  o.homography_solver = "closed_form";
  EXPECT_NE(make_controller("hvs", o, &why), nullptr);
}

// episodes.csv of a sweep, wall_us blanked, as rows.
std::vector<std::string> rows(const spec::Spec& s) {
  const SweepPlan plan = make_plan(s);
  SweepRunOptions opts;
  opts.threads = 2;
  const SweepOutput out = run_sweep(plan, opts);
  std::ostringstream os;
  write_episodes_csv(os, plan.episodes, out.results, nullptr);
  std::istringstream in(os.str());
  std::vector<std::string> lines;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> cols;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cols.push_back(c);
    cols[13] = "-";  // wall_us
    std::string joined;
    for (size_t i = 0; i < cols.size(); ++i) joined += (i ? "," : "") + cols[i];
    lines.push_back(joined);
  }
  return lines;
}

spec::Spec parsed(const std::string& text) {
  const ParseResult r = spec::parse_spec_string(text, "t.yaml");
  EXPECT_TRUE(r.spec) << all_errors(r);
  return r.spec ? *r.spec : spec::Spec();
}

TEST(ControllerEntries, VariantsSideBySideGiveTheRowsOfSeparateRuns) {
  const std::string grid =
      "task: {magnitudes: [60, 120]}\ndepth: [true, goal]\n"
      "noise: {sigma_px: [0, 0.5], trials: 3}\n";
  const spec::Spec both = parsed(
      "name: both\ncontrollers: [ibvs, {name: mean, law: ibvs, options: {interaction: mean}}]\n"
      "gains: {auto: false, ibvs: 0.15, mean: 0.15}\n" + grid);
  const spec::Spec plain =
      parsed("name: plain\ncontrollers: [ibvs]\ngains: {auto: false, ibvs: 0.15}\n" + grid);
  const spec::Spec alone = parsed(
      "name: alone\ncontrollers: [ibvs]\noptions: {interaction: mean}\n"
      "gains: {auto: false, ibvs: 0.15}\n" + grid);
  const std::vector<std::string> b = rows(both), p = rows(plain), a = rows(alone);
  ASSERT_EQ(b.size(), p.size() + a.size());
  ASSERT_EQ(p.size(), 2u * 2 * 2 * 3);
  for (size_t i = 0; i < p.size(); ++i) EXPECT_EQ(b[i], p[i]);
  int differ = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    std::string renamed = a[i];
    ASSERT_EQ(renamed.rfind("ibvs,", 0), 0u);
    renamed.replace(0, 4, "mean");
    EXPECT_EQ(b[p.size() + i], renamed);
    differ += a[i].substr(4) != p[i].substr(4);
  }
  EXPECT_GT(differ, 0);  // the variant is another law: its rows are its own
}

TEST(ControllerEntries, PluginEntriesAreBoundByTheCaller) {
  const spec::Spec s = parsed(
      "name: p\ntask: {magnitudes: [30]}\ngains: {auto: false, mine: 0.1}\n"
      "controllers: [{name: mine, plugin: libmine.so, options: {v_max_m: 0.01, k: 3}}]\n");
  ASSERT_EQ(s.servo().controllers.size(), 1u);
  EXPECT_EQ(s.servo().controllers[0].kind, ControllerEntry::Kind::kPlugin);
  EXPECT_EQ(s.servo().controllers[0].params.at("v_max_m"), 0.01);
  const SweepPlan plan = make_plan(s);
  EXPECT_EQ(plan.setup.controllers.at("mine").options.params.at("k"), 3.0);
  EXPECT_FALSE(plan.setup.controllers.at("mine").make);
  EXPECT_THROW(run_sweep(plan, SweepRunOptions()), std::logic_error);
  const ParseResult bad = spec::parse_spec_string(
      "name: p\ntask: {magnitudes: [30]}\ncontrollers: [{name: m, plugin: x.so, options: {k: fast}}]\n",
      "p.yaml");
  ASSERT_EQ(bad.errors.size(), 1u) << all_errors(bad);
  EXPECT_EQ(bad.errors[0].str(),
            "p.yaml:3:52: controllers[0].options.k: wrong type: got 'fast' (expected a number)");
}

}  // namespace
}  // namespace vs
