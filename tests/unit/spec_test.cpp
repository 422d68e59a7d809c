// The spec front door: YAML -> Spec with every check, Spec -> YAML/JSON, --set overrides.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "control/controller.h"
#include "spec/did_you_mean.h"
#include "spec/expectations.h"
#include "spec/spec_yaml.h"

namespace vs::spec {
namespace {

const std::string kBadDir = std::string(VS_SOURCE_DIR) + "/tests/unit/spec_bad/";

std::string known_controllers() {
  std::string s;
  for (const std::string& n : controller_names()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// A spec using every section with non-default values.
const char* kFullSpec = R"(name: full_spec-1.0
description: "every section"
paper: "4.1"
study: servo
seed: 18446744073709551615
camera:
  focal_length_m: 0.008
  pixel_size_m: 1.0e-5
  principal_point_px: [321.5, 242]
  image_size_px: [640, 480]
target: {half_size_m: 0.12, depth_m: 1.5}
task:
  kind: optical_axis_rotation
  magnitudes: {from: 30, to: 210, step: 30}
controllers: [ibvs]
depth: [true, goal, initial]
noise: {sigma_px: {from: 0, to: 0.8, step: 0.1}, trials: 3}
gains:
  auto: {iterations: 25, translation_m: 0.05, rotation_deg: 5}
  ibvs: [0.1, 0.1, 0.2, 0.3, 0.3, 0.4]
options: {interaction: desired, homography: refined, first_normal: goal_normal,
          reference_point: 2, angle_points: [1, 3]}
halt: {converged_on: max, converged_px: 0.5, steady_rule: endpoints, steady_px: 0.5,
       steady_window: 10, max_iterations: 500, retreat_m: 5, excursion_px: 2000,
       check_initial: true}
record:
  - {controller: ibvs, magnitude: [30, 90], depth: true, sigma_px: 0.3}
  - {magnitude: 210, trial: [0, 2]}
plant: {kind: kinematic}
telemetry: {enabled: false, url: "memq://", channel_prefix: T1_, state: every_n, every_n: 10,
            max_state_rate_hz: 50}
)";

const char* kMinimalSpec = "name: minimal\ntask: {magnitudes: 30}\ncontrollers: ibvs\n";

std::string all_errors(const ParseResult& r) {
  std::string s;
  for (const SpecError& e : r.errors) s += e.str() + "\n";
  return s;
}

TEST(SpecParse, FullSpecReadsEveryValue) {
  const ParseResult r = parse_spec_string(kFullSpec, "full.yaml");
  ASSERT_TRUE(r.spec) << all_errors(r);
  const Spec& s = *r.spec;
  EXPECT_EQ(s.name, "full_spec-1.0");
  EXPECT_EQ(s.description, "every section");
  EXPECT_EQ(s.paper, "4.1");
  EXPECT_EQ(s.seed, 18446744073709551615ull);
  EXPECT_EQ(s.camera.focal_length_m, 0.008);
  EXPECT_EQ(s.camera.principal_point_px[1], 242.0);
  EXPECT_EQ(s.camera.image_size_px[0], 640);
  EXPECT_EQ(s.target.half_size_m, 0.12);
  EXPECT_EQ(s.task.magnitudes.values,
            (std::vector<double>{30, 60, 90, 120, 150, 180, 210}));
  // The range's values are the doubles nearest the decimals, not from + i*step's rounding.
  EXPECT_EQ(s.noise.sigma_px.values,
            (std::vector<double>{0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8}));
  EXPECT_EQ(s.servo().depth,
            (std::vector<DepthMode>{DepthMode::kTrue, DepthMode::kGoal, DepthMode::kInitial}));
  EXPECT_TRUE(s.servo().gains.automatic);
  EXPECT_EQ(s.servo().gains.auto_iterations, 25);
  ASSERT_EQ(s.servo().gains.explicit_gains.count("ibvs"), 1u);
  EXPECT_EQ(s.servo().gains.explicit_gains.at("ibvs")[5], 0.4);
  EXPECT_EQ(s.servo().options.interaction, "desired");
  EXPECT_EQ(s.servo().options.angle_points[1], 3);
  EXPECT_EQ(s.servo().halt.converged_on, HaltRules::ErrorNorm::kMax);
  EXPECT_EQ(s.servo().halt.steady_rule, HaltRules::SteadyRule::kEndpoints);
  EXPECT_EQ(s.servo().halt.steady_window, 10);
  EXPECT_TRUE(s.servo().halt.check_initial);
  ASSERT_EQ(s.servo().record.size(), 2u);
  EXPECT_EQ(s.servo().record[0].controller, (std::vector<std::string>{"ibvs"}));
  EXPECT_EQ(s.servo().record[0].magnitude, (std::vector<double>{30, 90}));
  EXPECT_EQ(s.servo().record[0].depth, (std::vector<DepthMode>{DepthMode::kTrue}));
  EXPECT_EQ(s.servo().record[0].trial, (std::vector<int>{0}));  // the default of a record entry
  EXPECT_TRUE(s.servo().record[1].controller.empty());          // left out: matches every controller
  EXPECT_EQ(s.servo().record[1].trial, (std::vector<int>{0, 2}));
  EXPECT_FALSE(s.servo().telemetry.enabled);
  EXPECT_EQ(s.servo().telemetry.state, "every_n");
  EXPECT_EQ(s.servo().telemetry.channel_prefix, "T1_");
}

TEST(SpecParse, RoundTripsThroughYamlAndJson) {
  const ParseResult a = parse_spec_string(kFullSpec, "full.yaml");
  ASSERT_TRUE(a.spec) << all_errors(a);
  const std::string text = to_yaml_string(*a.spec);
  const ParseResult b = parse_spec_string(text, "resolved.yaml");
  ASSERT_TRUE(b.spec) << all_errors(b) << text;
  EXPECT_EQ(to_json(*a.spec), to_json(*b.spec)) << text;
  EXPECT_EQ(text, to_yaml_string(*b.spec));  // a fixed point
  // The YAML node form reads back the same.
  const YAML::Node node = to_yaml(*a.spec);
  EXPECT_EQ(node["noise"]["sigma_px"].size(), 9u);
  EXPECT_EQ(node["seed"].as<std::uint64_t>(), 18446744073709551615ull);
  // Strings that look like numbers stay strings.
  EXPECT_EQ(node["paper"].Tag(), "!");
  const nlohmann::json j = to_json(*a.spec);
  EXPECT_EQ(j["paper"], "4.1");
  EXPECT_EQ(j["depth"][0], "true");
  EXPECT_EQ(j["halt"]["max_iterations"], 500);
  EXPECT_EQ(j["gains"]["auto"]["iterations"], 25);
  EXPECT_EQ(j["task"]["magnitudes"].size(), 7u);
}

// A spec without controllers is refused for the missing key, also when a --set (which looks for
// the entries' names) is given.
TEST(SpecParse, MissingControllersWithAnOverride) {
  EXPECT_EQ(all_errors(parse_spec_string("name: s\ntask: {magnitudes: 30}\n", "s.yaml",
                                         {"noise.trials=2"})),
            "s.yaml:1:1: controllers: missing required key 'controllers' (expected a list of "
            "controller names)\n");
}

// A homography study has the study's keys alone: the servo loop's are errors naming the study
// that has them, and the resolved spec writes none of them.
TEST(SpecParse, HomographyStudyHasOnlyItsKeys) {
  const ParseResult bad = parse_spec_string(
      "name: h\nstudy: homography\ntask: {magnitudes: 30}\ncontrollers: [hvs]\n"
      "halt: {max_iterations: 10}\ntelemetry: {enabled: false}\n"
      "options: {first_normal: goal_normal, homography: refined}\n", "h.yaml");
  EXPECT_EQ(all_errors(bad),
            "h.yaml:4:14: controllers: controllers is only used with study: servo (expected "
            "study: servo, or no controllers)\n"
            "h.yaml:5:7: halt: halt is only used with study: servo (expected study: servo, or "
            "no halt)\n"
            "h.yaml:6:12: telemetry: telemetry is only used with study: servo (expected study: "
            "servo, or no telemetry)\n"
            "h.yaml:7:50: options.homography: options.homography is only used with study: servo "
            "(expected study: servo, or no options.homography)\n");
  const ParseResult ok = parse_spec_string(
      "name: h\nstudy: homography\ntask: {kind: feature_rotation, magnitudes: 30}\n"
      "noise: {sigma_px: [0, 0.5], trials: 3}\noptions: {first_normal: goal_normal}\n", "h.yaml");
  ASSERT_TRUE(ok.spec) << all_errors(ok);
  const std::string yaml = to_yaml_string(*ok.spec);
  for (const char* servo_only : {"controllers", "depth", "gains", "halt", "record", "plant",
                                 "telemetry", "expect"})
    EXPECT_EQ(yaml.find("\n" + std::string(servo_only) + ":"), std::string::npos)
        << servo_only << " in\n" << yaml;
  const ParseResult back = parse_spec_string(yaml, "resolved.yaml");
  ASSERT_TRUE(back.spec) << all_errors(back);
  EXPECT_EQ(to_yaml_string(*back.spec), yaml);
  EXPECT_EQ(back.spec->homography().options.first_normal, "goal_normal");
  // With --set too (which looks for the controllers' names: there are none).
  EXPECT_TRUE(parse_spec_string("name: h\nstudy: homography\ntask: {magnitudes: 30}\n",
                                "h.yaml", {"noise.trials=2"}).spec);
}

TEST(SpecParse, DefaultsAreTheStructDefaults) {
  const ParseResult r = parse_spec_string(kMinimalSpec, "min.yaml");
  ASSERT_TRUE(r.spec) << all_errors(r);
  Spec expected;
  expected.name = "minimal";
  expected.task.magnitudes.values = {30};
  expected.servo().controllers = {"ibvs"};
  EXPECT_EQ(to_json(*r.spec), to_json(expected));
  // And those are the paper's values (section 3.2, 3.4).
  const nlohmann::json j = to_json(*r.spec);
  EXPECT_EQ(j["camera"]["focal_length_m"], 0.0078);
  EXPECT_EQ(j["target"]["depth_m"], 1.4);
  EXPECT_EQ(j["halt"]["converged_px"], 1.0);
  EXPECT_EQ(j["halt"]["steady_px"], 0.1);
  EXPECT_EQ(j["halt"]["steady_window"], 5);
  EXPECT_EQ(j["halt"]["max_iterations"], 300);
  EXPECT_EQ(j["halt"]["retreat_m"], 10.0);
  EXPECT_EQ(j["halt"]["excursion_px"], 3000.0);
  EXPECT_EQ(j["depth"], nlohmann::json::array({"true"}));
  EXPECT_EQ(j["noise"]["sigma_px"], nlohmann::json::array({0.0}));
  EXPECT_EQ(j["gains"]["auto"]["iterations"], 30);
  EXPECT_EQ(j["plant"]["kind"], "kinematic");
  // Kind-specific keys are left out of the resolved spec when the kind does not use them.
  EXPECT_FALSE(j["task"].contains("pose"));
  EXPECT_FALSE(j["task"].contains("feature_axis"));
}

TEST(SpecParse, ShorthandsAndKinds) {
  {
    const ParseResult r = parse_spec_string(
        "name: a\ntask: {kind: pose, pose: {translation_m: [0, 0, -0.5], theta_u_deg: [0, 0, 90]}}\n"
        "controllers: [ibvs]\ndepth: goal\ngains: auto\nplant: puma560\n",
        "a.yaml");
    ASSERT_TRUE(r.spec) << all_errors(r);
    EXPECT_EQ(r.spec->task.kind, TaskKind::kPose);
    EXPECT_EQ(r.spec->task.magnitudes.values, std::vector<double>{1.0});  // pose default
    EXPECT_EQ(r.spec->task.pose_translation_m[2], -0.5);
    EXPECT_EQ(r.spec->task.pose_theta_u_deg[2], 90.0);
    EXPECT_EQ(r.spec->servo().depth, std::vector<DepthMode>{DepthMode::kGoal});
    EXPECT_TRUE(r.spec->servo().plant.is_puma560());
    const std::string text = to_yaml_string(*r.spec);
    const ParseResult b = parse_spec_string(text, "b.yaml");
    ASSERT_TRUE(b.spec) << all_errors(b) << text;
    EXPECT_EQ(to_json(*r.spec), to_json(*b.spec));
  }
  {
    // `depth: true` is a YAML bool; quoted or not it is the depth mode "true".
    for (const char* d : {"true", "\"true\"", "[true]"}) {
      const ParseResult r = parse_spec_string(
          std::string("name: a\ntask: {magnitudes: 30}\ncontrollers: [ibvs]\ndepth: ") + d + "\n",
          "a.yaml");
      ASSERT_TRUE(r.spec) << d << all_errors(r);
      EXPECT_EQ(r.spec->servo().depth, std::vector<DepthMode>{DepthMode::kTrue});
    }
  }
  {
    // One gain for all six DOF; auto off when every controller has explicit gains.
    const ParseResult r = parse_spec_string(
        "name: a\ntask: {magnitudes: 30}\ncontrollers: [ibvs]\ngains: {auto: false, ibvs: 0.2}\n",
        "a.yaml");
    ASSERT_TRUE(r.spec) << all_errors(r);
    EXPECT_FALSE(r.spec->servo().gains.automatic);
    EXPECT_EQ(r.spec->servo().gains.explicit_gains.at("ibvs"),
              (std::array<double, 6>{0.2, 0.2, 0.2, 0.2, 0.2, 0.2}));
    const ParseResult b = parse_spec_string(to_yaml_string(*r.spec), "b.yaml");
    ASSERT_TRUE(b.spec) << all_errors(b);
    EXPECT_FALSE(b.spec->servo().gains.automatic);
  }
}

TEST(SpecGrid, RangesAreInclusiveWithinATinyFractionOfAStep) {
  auto grid = [](const std::string& g) {
    const ParseResult r = parse_spec_string(
        "name: g\ntask: {kind: camera_y_rotation, magnitudes: " + g + "}\ncontrollers: [ibvs]\n",
        "g.yaml");
    EXPECT_TRUE(r.spec) << g << "\n" << all_errors(r);
    return r.spec ? r.spec->task.magnitudes.values : std::vector<double>{};
  };
  EXPECT_EQ(grid("{from: 210, to: 30, step: -60}"), (std::vector<double>{210, 150, 90, 30}));
  EXPECT_EQ(grid("{from: 5, to: 5, step: 1}"), (std::vector<double>{5}));
  // `to` off the grid: the last value is the last step before it.
  EXPECT_EQ(grid("{from: 10, to: 35, step: 10}"), (std::vector<double>{10, 20, 30}));
  // `to` short of the grid by 5e-11 steps still counts as on it (within 1e-9 of a step).
  EXPECT_EQ(grid("{from: 0, to: 0.99999999999, step: 0.2}").size(), 6u);
  EXPECT_EQ(grid("{from: 0, to: 0.9999, step: 0.2}").size(), 5u);
  EXPECT_EQ(grid("{from: -1, to: 1, step: 0.1}").size(), 21u);
  EXPECT_EQ(grid("{from: -1, to: 1, step: 0.1}")[10], 0.0);
  EXPECT_EQ(grid("[10, 80, 40]"), (std::vector<double>{10, 80, 40}));
  EXPECT_EQ(grid("{from: 1, to: 1000000, step: 1}").size(), 1000000u);
}

TEST(SpecDidYouMean, EditDistanceAndSuggestions) {
  EXPECT_EQ(edit_distance("trails", "trials"), 1);  // a transposition is one edit
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3);
  EXPECT_EQ(edit_distance("", "abc"), 3);
  EXPECT_EQ(edit_distance("same", "same"), 0);
  EXPECT_EQ(did_you_mean("controler", {"name", "controllers", "depth"}), "controllers");
  EXPECT_EQ(did_you_mean("Noise", {"name", "noise"}), "noise");
  EXPECT_EQ(did_you_mean("xyz", {"name", "seed"}), "");
  EXPECT_EQ(did_you_mean("sigma", {"sigma_px", "trials"}), "");  // 3 edits for 5 letters: no
  EXPECT_EQ(did_you_mean("sigma_p", {"sigma_px", "trials"}), "sigma_px");
}

TEST(SpecError, FormatsAsFileLineColumnKeyMessageExpected) {
  SpecError e{"a.yaml", 3, 7, "noise.trials", "0 is out of range", "an integer >= 1"};
  EXPECT_EQ(e.str(), "a.yaml:3:7: noise.trials: 0 is out of range (expected an integer >= 1)");
  SpecError f{"b.yaml", 0, 0, "", "cannot read the file", ""};
  EXPECT_EQ(f.str(), "b.yaml: cannot read the file");
}

// --- Bad specs: each fixture's full list of errors, exactly.

struct Expected {
  int line, column;
  std::string key_path, message, expected;
};

void expect_errors(const std::string& fixture, const std::vector<Expected>& want) {
  SCOPED_TRACE(fixture);
  const std::string path = kBadDir + fixture;
  const ParseResult r = parse_spec_file(path);
  EXPECT_FALSE(r.spec);
  ASSERT_EQ(r.errors.size(), want.size()) << all_errors(r);
  for (size_t i = 0; i < want.size(); ++i) {
    const SpecError& e = r.errors[i];
    EXPECT_EQ(e.file, path);
    EXPECT_EQ(e.line, want[i].line) << e.str();
    EXPECT_EQ(e.column, want[i].column) << e.str();
    EXPECT_EQ(e.key_path, want[i].key_path);
    EXPECT_EQ(e.message, want[i].message);
    EXPECT_EQ(e.expected, want[i].expected);
  }
}

TEST(SpecBad, UnknownKeySuggestsTheNearest) {
  expect_errors("unknown_key.yaml", {{6, 3, "noise.trails",
                                      "unknown key 'trails', did you mean 'trials'?",
                                      "one of: kind, sigma_px, trials, quantization_px, "
                                      "outlier_probability, outlier_px"}});
}

TEST(SpecBad, WrongTypeSaysWhatWasExpected) {
  expect_errors("wrong_type.yaml", {{5, 19, "camera.focal_length_m", "wrong type: got 'abc'",
                                     "a number in 0.0001..10"}});
  expect_errors("quoted_number.yaml", {{2, 7, "seed", "wrong type: got the string \"42\"",
                                        "an integer >= 0"}});
}

// Integers are decimal as YAML 1.2 reads them (a leading zero is not octal), and a tag says
// what a scalar is: !!str 42 is a string, refused where a number or a bool is expected.
TEST(SpecBad, LeadingZeroIsDecimalAndStrTagIsAString) {
  const ParseResult r = parse_spec_string(
      "name: s\nseed: 010\ntask: {magnitudes: [017]}\ncontrollers: [ibvs]\n"
      "noise: {sigma_px: 1, trials: 010}\n", "s.yaml");
  ASSERT_TRUE(r.spec) << all_errors(r);
  EXPECT_EQ(r.spec->seed, 10u);
  EXPECT_EQ(r.spec->noise.trials, 10);
  EXPECT_EQ(r.spec->task.magnitudes.values, std::vector<double>{17});
  const ParseResult core_tag = parse_spec_string(
      "name: s\nseed: !!int 42\ntask: {magnitudes: 30}\ncontrollers: [ibvs]\n", "s.yaml");
  ASSERT_TRUE(core_tag.spec) << all_errors(core_tag);
  EXPECT_EQ(core_tag.spec->seed, 42u);
  EXPECT_EQ(all_errors(parse_spec_string(
                "name: s\nseed: !!str 42\ntask: {magnitudes: 30}\ncontrollers: [ibvs]\n"
                "noise: {sigma_px: 1, trials: !!str 3}\ncamera: {undistort: !!str true}\n",
                "s.yaml")),
            "s.yaml:2:7: seed: wrong type: got the string \"42\" (expected an integer >= 0)\n"
            "s.yaml:5:30: noise.trials: wrong type: got the string \"3\" (expected an integer >= 1)\n"
            "s.yaml:6:21: camera.undistort: wrong type: got the string \"true\" (expected true or false)\n");
}

TEST(SpecBad, EmptyGrid) {
  expect_errors("empty_grid.yaml",
                {{4, 15, "task.magnitudes", "empty list", "at least one value"}});
}

TEST(SpecBad, NegativeSigma) {
  expect_errors("negative_sigma.yaml", {{4, 28, "noise.sigma_px[2]", "-0.1 is out of range",
                                         "a number in 0..1000"}});
}

TEST(SpecBad, RangeStepZeroWrongDirectionTooMany) {
  expect_errors("step_zero.yaml",
                {{3, 40, "task.magnitudes.step", "step is 0", "a non-zero step"}});
  expect_errors("wrong_direction.yaml",
                {{3, 40, "task.magnitudes.step", "step 10 goes away from 'to' (from 90 to 30)",
                  "a negative step"}});
  expect_errors("too_many_values.yaml", {{4, 15, "task.magnitudes",
                                          "the range has 10000001 values",
                                          "at most 1000000 values"}});
}

TEST(SpecBad, UnknownControllerListsTheKnownOnes) {
  expect_errors("unknown_controller.yaml",
                {{3, 21, "controllers[1]", "unknown controller 'ibsv', did you mean 'ibvs'?",
                  "one of: " + known_controllers()}});
}

TEST(SpecBad, DepthModes) {
  expect_errors("duplicate_depth.yaml",
                {{4, 21, "depth[2]", "duplicate entry 'true'", "each value once"}});
  expect_errors("unknown_depth.yaml",
                {{4, 8, "depth", "unknown depth mode 'ture', did you mean 'true'?",
                  "one of: true, goal, initial"}});
}

TEST(SpecBad, OutOfRangeValues) {
  expect_errors("trials_zero.yaml",
                {{6, 11, "noise.trials", "0 is out of range", "an integer >= 1"}});
  expect_errors("focal_negative.yaml", {{4, 26, "camera.focal_length_m",
                                         "-0.0078 is out of range", "a number in 0.0001..10"}});
  expect_errors("halt_ranges.yaml",
                {{5, 17, "halt.converged_px", "0 is out of range", "a number > 0"},
                 {6, 18, "halt.steady_window", "65 is out of range", "an integer in 1..64"},
                 {7, 19, "halt.max_iterations", "0 is out of range", "an integer in 1..100000"}});
  expect_errors("options_points.yaml",
                {{5, 20, "options.reference_point",
                  "point 4 is not on the target (the target has 4 points)",
                  "a point of the target, 0..3"},
                 {6, 17, "options.angle_points", "the two points are the same",
                  "two different points in 0..63"}});
}

TEST(SpecBad, RecordSelectorsMustSelectSomething) {
  expect_errors("record_selectors.yaml",
                {{6, 35, "record[0].magnitude", "magnitude 45 is not on task.magnitudes",
                  "one of: 30, 60, 90"},
                 {7, 17, "record[1].trial[1]", "trial 2 is not run (noise.trials is 2)",
                  "a trial in 0..1"}});
}

TEST(SpecBad, RecordControllerMustBeInControllers) {
  // hvs is registered (a typo would be "unknown controller") but not run by this spec.
  expect_errors("record_controller.yaml",
                {{5, 24, "record[0].controller[1]", "controller 'hvs' is not in controllers",
                  "one of: ibvs"}});
}

TEST(SpecBad, MissingRequiredKeys) {
  expect_errors(
      "missing_required.yaml",
      {{1, 1, "task", "missing required key 'task'", "a map with kind and magnitudes"},
       {1, 1, "controllers", "missing required key 'controllers'", "a list of controller names"},
       {2, 1, "controller", "unknown key 'controller', did you mean 'controllers'?",
        "one of: name, description, paper, study, seed, camera, target, task, controllers, "
        "depth, noise, gains, options, halt, record, plant, telemetry, expect"}});
}

TEST(SpecBad, YamlSyntaxErrorHasAPosition) {
  expect_errors("syntax_error.yaml",
                {{2, 27, "", "YAML syntax error: illegal flow end", ""}});
}

TEST(SpecBad, NameCharacters) {
  expect_errors("bad_name.yaml", {{1, 7, "name", "'bad/name' has the character '/'",
                                   "a name of letters, digits, '_', '.' or '-', not starting "
                                   "with '.', at most 100 characters"}});
}

TEST(SpecBad, KindSpecificKeysAndImpossibleMagnitudes) {
  expect_errors("kind_keys.yaml",
                {{4, 25, "task.magnitudes[2]",
                  "magnitude 1.4 m puts the camera on or behind the target plane",
                  "magnitudes < target.depth_m = 1.4"},
                 {5, 17, "task.feature_axis",
                  "task.feature_axis is only used with kind: feature_rotation",
                  "no task.feature_axis for kind optical_axis_translation"}});
}

TEST(SpecBad, Gains) {
  expect_errors("gains_shape.yaml",
                {{5, 22, "gains.auto.iterations", "0 is out of range", "an integer in 1..10000"},
                 {6, 9, "gains.ibvs", "wrong length: got 3 values",
                  "6 gains >= 0 [Tx, Ty, Tz, wx, wy, wz], or one gain for all"},
                 {7, 3, "gains.ibsv", "unknown key 'ibsv', did you mean 'ibvs'?",
                  "one of: auto, " + known_controllers()}});
  expect_errors("gains_no_auto.yaml",
                {{4, 8, "gains", "no gains for controller 'ibvs' and auto is false",
                  "gains.ibvs: [6 gains], or auto"}});
}

TEST(SpecBad, TelemetryAndPlant) {
  expect_errors("telemetry_plant.yaml",
                {{4, 20, "telemetry.state", "unknown value 'all'",
                  "one of: recorded, every_n, none"},
                 {4, 34, "telemetry.every_n", "0 is out of range", "an integer >= 1"},
                 {5, 8, "plant", "unknown plant 'kinemattic', did you mean 'kinematic'?",
                  "one of: kinematic, puma560"}});
}

TEST(SpecBad, UnreadableFile) {
  const ParseResult r = parse_spec_file(kBadDir + "no_such_file.yaml");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].str(), kBadDir + "no_such_file.yaml: cannot read the file "
                                         "(expected a readable YAML file)");
}

TEST(SpecBad, EveryFixtureIsRefused) {
  // Guards against a fixture that silently became valid.
  for (const char* f :
       {"unknown_key", "wrong_type", "quoted_number", "empty_grid", "negative_sigma",
        "step_zero", "wrong_direction", "too_many_values", "unknown_controller",
        "duplicate_depth", "unknown_depth", "trials_zero", "focal_negative", "halt_ranges",
        "options_points", "record_selectors", "missing_required", "syntax_error", "bad_name",
        "kind_keys", "gains_shape", "gains_no_auto", "telemetry_plant", "record_controller", "expect_bad"}) {
    const ParseResult r = parse_spec_file(kBadDir + f + ".yaml");
    EXPECT_FALSE(r.spec) << f;
    EXPECT_FALSE(r.errors.empty()) << f;
  }
}

// --- --set overrides.

TEST(SpecSet, OverridesReplaceOrAddNodesBeforeValidation) {
  const ParseResult r = parse_spec_string(
      kFullSpec, "full.yaml",
      {"noise.trials=5", "task.magnitudes={from: 10, to: 20, step: 5}", "record[0].magnitude=[10, 20]",
       "record[1].magnitude=10",
       "telemetry.enabled=true", "halt.steady_window=7", "description=changed"});
  ASSERT_TRUE(r.spec) << all_errors(r);
  EXPECT_EQ(r.spec->noise.trials, 5);
  EXPECT_EQ(r.spec->task.magnitudes.values, (std::vector<double>{10, 15, 20}));
  EXPECT_EQ(r.spec->servo().record[0].magnitude, (std::vector<double>{10, 20}));
  EXPECT_EQ(r.spec->servo().record[1].magnitude, (std::vector<double>{10}));
  // Record selectors must stay on the grid: overriding only the grid is refused.
  const ParseResult g = parse_spec_string(kFullSpec, "full.yaml", {"task.magnitudes=[10]"});
  ASSERT_EQ(g.errors.size(), 3u) << all_errors(g);
  EXPECT_EQ(g.errors[0].str(), "full.yaml:27:36: record[0].magnitude[0]: magnitude 30 is not on "
                               "task.magnitudes (expected one of: 10)");
  EXPECT_TRUE(r.spec->servo().telemetry.enabled);
  EXPECT_EQ(r.spec->servo().halt.steady_window, 7);
  EXPECT_EQ(r.spec->description, "changed");
  // A section the file does not have is created.
  const ParseResult m = parse_spec_string(kMinimalSpec, "min.yaml", {"telemetry.state=none"});
  ASSERT_TRUE(m.spec) << all_errors(m);
  EXPECT_EQ(m.spec->servo().telemetry.state, "none");
  // Controller names may hold a dot.
  const ParseResult d = parse_spec_string(kMinimalSpec, "min.yaml",
                                          {"controllers=[ibvs, 2.5d]", "gains.2.5d=0.3"});
  ASSERT_TRUE(d.spec) << all_errors(d);
  EXPECT_EQ(d.spec->servo().gains.explicit_gains.at("2.5d")[4], 0.3);
  // The last --set of a key wins.
  const ParseResult l = parse_spec_string(kMinimalSpec, "min.yaml", {"seed=1", "seed=2"});
  ASSERT_TRUE(l.spec) << all_errors(l);
  EXPECT_EQ(l.spec->seed, 2u);
}

TEST(SpecSet, BadOverridesAreReportedAgainstTheSetArgument) {
  auto errors = [](const std::vector<std::string>& sets) {
    return parse_spec_string(kMinimalSpec, "min.yaml", sets).errors;
  };
  {
    const auto e = errors({"noise.trials=abc"});
    ASSERT_EQ(e.size(), 1u);
    // Column 14: 'abc' is the 14th character of "noise.trials=abc".
    EXPECT_EQ(e[0].str(),
              "--set:1:14: noise.trials: wrong type: got 'abc' (expected an integer >= 1)");
  }
  {
    const auto e = errors({"noise.sigma_px=[0, -1]"});
    ASSERT_EQ(e.size(), 1u);
    EXPECT_EQ(e[0].str(),
              "--set:1:20: noise.sigma_px[1]: -1 is out of range (expected a number in 0..1000)");
  }
  {
    const auto e = errors({"noise.trails=5"});
    ASSERT_EQ(e.size(), 1u);
    EXPECT_EQ(e[0].str(),
              "--set:1:1: noise.trails: unknown key 'trails', did you mean 'trials'? "
              "(expected one of: kind, sigma_px, trials, quantization_px, outlier_probability, "
            "outlier_px)");
  }
  {
    const auto e = errors({"name.x=1"});
    ASSERT_EQ(e.size(), 1u);
    EXPECT_EQ(e[0].str(), "--set:1:1: name.x: cannot set 'name.x': 'name' is not a map "
                          "(expected a path through maps)");
  }
  {
    const auto e = errors({"seed"});
    ASSERT_EQ(e.size(), 1u);
    EXPECT_EQ(e[0].str(),
              "--set:1:1: 'seed' is not key.path=value (expected key.path=value, e.g. "
              "noise.trials=10)");
  }
  {
    const auto e = errors({"record[3].trial=1"});
    ASSERT_EQ(e.size(), 1u);
    EXPECT_EQ(e[0].message, "cannot set 'record[3].trial': 'record' has no element 3");
  }
  {
    const auto e = errors({"seed=[1,"});
    ASSERT_EQ(e.size(), 1u);
    EXPECT_EQ(e[0].file, "--set");
    EXPECT_EQ(e[0].key_path, "seed");
    EXPECT_EQ(e[0].message.rfind("YAML syntax error in the value", 0), 0u) << e[0].str();
  }
  {
    // File errors come first, then --set errors; all are reported.
    const ParseResult r = parse_spec_file(kBadDir + "trials_zero.yaml", {"seed=-1"});
    ASSERT_EQ(r.errors.size(), 2u) << all_errors(r);
    EXPECT_EQ(r.errors[0].key_path, "noise.trials");
    EXPECT_EQ(r.errors[1].str(), "--set:1:6: seed: wrong type: got '-1' (expected an integer >= 0)");
    // An override can also fix the file.
    EXPECT_TRUE(parse_spec_file(kBadDir + "trials_zero.yaml", {"noise.trials=1"}).spec);
  }
}

// --- expect:

const char* kExpectSpec = R"(name: expect_spec
task: {magnitudes: {from: 30, to: 210, step: 30}}
controllers: [ibvs]
depth: [true, goal]
noise: {sigma_px: [0, 0.5], trials: 2}
expect:
  - id: true_depth_converges
    paper: "4.1.1"
    claim: IBVS with true depth zeroes the error up to 150 deg
    where: {controller: ibvs, depth: true, magnitude: {from: 30, to: 150}}
    outcome: success
  - id: rate
    where: {sigma_px: 0.5}
    success_rate: {min: 0.5}
  - id: retreat
    where: {magnitude: [180, 210], depth: goal}
    metric: max_camera_distance_m
    min: 1
    max: 10
  - id: iterations_mean
    metric: iterations
    mean: {max: 60}
    status: known_difference
    reason: the paper counts differently
)";

TEST(SpecExpect, ParsesEveryConditionKindAndRoundTrips) {
  const ParseResult r = parse_spec_string(kExpectSpec, "e.yaml");
  ASSERT_TRUE(r.spec) << all_errors(r);
  const std::vector<Expectation>& x = r.spec->servo().expect;
  ASSERT_EQ(x.size(), 4u);
  EXPECT_EQ(x[0].id, "true_depth_converges");
  EXPECT_EQ(x[0].paper, "4.1.1");
  EXPECT_EQ(x[0].kind, Expectation::Kind::kOutcome);
  EXPECT_EQ(x[0].outcome, std::vector<std::string>{"success"});
  EXPECT_TRUE(x[0].where.magnitude.is_range);
  EXPECT_EQ(x[0].where.magnitude.to, 150.0);
  EXPECT_EQ(x[0].where.depth, std::vector<DepthMode>{DepthMode::kTrue});
  // The position of where:, for the evaluator's empty-selection error.
  EXPECT_EQ(x[0].source_file, "e.yaml");
  EXPECT_EQ(x[0].source_line, 10);
  EXPECT_EQ(x[0].source_column, 12);
  EXPECT_EQ(x[1].kind, Expectation::Kind::kSuccessRate);
  EXPECT_EQ(x[1].min, 0.5);
  EXPECT_FALSE(x[1].max);
  EXPECT_EQ(x[2].kind, Expectation::Kind::kMetric);
  EXPECT_EQ(x[2].metric, "max_camera_distance_m");
  EXPECT_FALSE(x[2].mean);
  EXPECT_EQ(x[2].where.magnitude.values, (std::vector<double>{180, 210}));
  EXPECT_EQ(x[3].kind, Expectation::Kind::kMetric);
  EXPECT_TRUE(x[3].mean);
  EXPECT_EQ(x[3].max, 60.0);
  EXPECT_EQ(x[3].status, "known_difference");
  // No where: the position of the entry itself.
  EXPECT_EQ(x[3].source_line, 20);
  EXPECT_EQ(x[3].source_column, 5);

  const std::string text = to_yaml_string(*r.spec);
  const ParseResult b = parse_spec_string(text, "resolved.yaml");
  ASSERT_TRUE(b.spec) << all_errors(b) << text;
  EXPECT_EQ(to_json(*r.spec), to_json(*b.spec)) << text;
  const nlohmann::json j = to_json(*r.spec);
  EXPECT_EQ(j["expect"][1]["success_rate"], (nlohmann::json{{"min", 0.5}}));
  EXPECT_EQ(j["expect"][3]["mean"], (nlohmann::json{{"max", 60.0}}));
  EXPECT_FALSE(j["expect"][3].contains("min"));
  EXPECT_EQ(j["expect"][0]["status"], "expected");
}

TEST(SpecExpect, BadExpectationsAreRefusedWithPositions) {
  // The summarised metrics of episode/metrics.csv, in table order.
  std::string metrics = "one of: ";
  for (const std::string& m : expectation_metric_names())
    metrics += (metrics.size() > 8 ? ", " : "") + m;
  expect_errors(
      "expect_bad.yaml",
      {{5, 5, "expect[0]", "the expectation has no condition",
        "one of outcome:, success_rate: or metric:"},
       {9, 19, "expect[1].success_rate", "a second condition ('outcome' is already given)",
        "one condition per expectation"},
       {11, 26, "expect[2].outcome[1]", "unknown outcome 'retreet', did you mean 'retreat'?",
        "one of: success, failure, converged, steady, timeout, retreat, depth, excursion, "
        "joint_limit, feature_lost, unreachable, numerical"},
       {12, 13, "expect[2].status", "a known difference needs a reason",
        "reason: why vsbench differs"},
       {14, 13, "expect[3].metric",
        "unknown value 'max_camera_distance', did you mean 'max_camera_distance_m'?", metrics},
       {17, 25, "expect[4].success_rate.min", "1.5 is out of range", "a number in 0..1"},
       {19, 24, "expect[5].where.magnitude", "no value of task.magnitudes lies in 100..200",
        "a range holding one of: 30, 60"},
       {19, 53, "expect[5].where.depth", "depth 'goal' is not in depth", "one of: true"},
       {21, 9, "expect[6].id", "duplicate id 'no_condition'", "a unique id"},
       {22, 13, "expect[6].metric", "the metric has no bound", "min:, max:, or mean: {min, max}"},
       {25, 26, "expect[7].mean.max", "max 40 is below min 50", "min <= max"}});
}

// Synthetic results: controller ibvs, task 1, magnitudes 30..210 step 30, depth true_depth and
// goal_depth (the results names), sigma 0 and 0.5, two trials. Outcomes and metrics are simple
// functions of the cell, so each verdict below can be worked out by hand.
std::vector<EpisodeRow> synthetic_rows() {
  std::vector<EpisodeRow> rows;
  for (double m = 30; m <= 210; m += 30)
    for (const char* d : {"true_depth", "goal_depth"})
      for (double s : {0.0, 0.5})
        for (int t = 0; t < 2; ++t) {
          EpisodeRow r;
          r.controller = "ibvs";
          r.task = "optical_axis_rotation";
          r.magnitude = m;
          r.depth = d;
          r.sigma_px = s;
          r.trial = t;
          // true depth: converged up to 150 deg, retreat beyond; goal depth: steady up to
          // 180 deg, then timeout. Noise turns trial 1 at sigma 0.5 into a timeout.
          const bool noisy_fail = s > 0 && t == 1;
          if (std::string(d) == "true_depth")
            r.outcome = noisy_fail ? "timeout" : m <= 150 ? "converged" : "retreat";
          else
            r.outcome = noisy_fail ? "timeout" : m <= 180 ? "steady" : "timeout";
          r.iterations = m / 3;                         // 10 .. 70
          r.max_camera_distance_m = m <= 150 ? 0.5 : m / 10;  // 18, 21 beyond 150
          r.final_error_px = s;
          rows.push_back(r);
        }
  return rows;
}

Expectation parse_one(const std::string& entry) {
  const std::string text =
      "name: e\ntask: {magnitudes: {from: 30, to: 210, step: 30}}\ncontrollers: [ibvs]\n"
      "depth: [true, goal]\nnoise: {sigma_px: [0, 0.5], trials: 2}\nexpect:\n  - " +
      entry + "\n";
  const ParseResult r = parse_spec_string(text, "x.yaml");
  EXPECT_TRUE(r.spec) << entry << "\n" << all_errors(r);
  return r.spec ? r.spec->servo().expect.at(0) : Expectation{};
}

Verdict verdict_of(const std::string& entry) {
  const std::vector<Verdict> v = evaluate({parse_one(entry)}, synthetic_rows());
  EXPECT_EQ(v.size(), 1u);
  return v.at(0);
}

TEST(SpecExpect, OutcomeConditionWithWordsAndShorthands) {
  Verdict v = verdict_of("{id: a, where: {depth: true, sigma_px: 0, magnitude: {from: 30, to: 150}}, "
                         "outcome: success}");
  EXPECT_EQ(v.result, Verdict::Result::kPass) << v.measured;
  EXPECT_EQ(v.selected, 5 * 2);  // 30..150 inclusive = 5 magnitudes, 2 trials
  EXPECT_EQ(v.measured, "converged 10");
  EXPECT_STREQ(v.verdict(), "pass");
  // Through 180: the 180 deg episodes retreat.
  v = verdict_of("{id: a, where: {depth: true, sigma_px: 0, magnitude: {from: 30, to: 180}}, "
                 "outcome: [converged, steady]}");
  EXPECT_EQ(v.result, Verdict::Result::kFail);
  EXPECT_TRUE(v.fails_run());
  EXPECT_EQ(v.measured, "converged 10, retreat 2; 2 not converged|steady, first: ibvs magnitude "
                        "180 depth true_depth sigma_px 0 trial 0 retreat");
  v = verdict_of("{id: a, where: {depth: true, sigma_px: 0, magnitude: [180, 210]}, "
                 "outcome: failure}");
  EXPECT_EQ(v.result, Verdict::Result::kPass) << v.measured;
  EXPECT_EQ(v.measured, "retreat 4");
  v = verdict_of("{id: a, where: {depth: goal, magnitude: 210}, outcome: timeout}");
  EXPECT_EQ(v.result, Verdict::Result::kPass) << v.measured;
  v = verdict_of("{id: a, where: {depth: goal}, outcome: [steady]}");
  EXPECT_EQ(v.result, Verdict::Result::kFail);
  // Steady through 180 deg (6 magnitudes x 4 episodes) but for the 6 noisy trials; 210 deg's
  // 4 episodes and the noisy 6 time out.
  EXPECT_EQ(v.measured.substr(0, 22), "steady 18, timeout 10;");
}

TEST(SpecExpect, SuccessRateBoundsAreInclusive) {
  // depth true, all sigma: per magnitude 4 episodes, 30..150 succeed except the noisy trial:
  // 5 x 3 = 15 of 28.
  Verdict v = verdict_of("{id: r, where: {depth: true}, success_rate: {min: 0.5}}");
  EXPECT_EQ(v.result, Verdict::Result::kPass) << v.measured;
  EXPECT_EQ(v.measured, "0.5357 (15 of 28 succeeded; expected >= 0.5)");
  v = verdict_of("{id: r, where: {depth: true}, success_rate: {max: 0.5}}");
  EXPECT_EQ(v.result, Verdict::Result::kFail);
  // Exactly on the bound: 1 of 2 (magnitude 30, sigma 0.5) with min 0.5 and max 0.5.
  v = verdict_of("{id: r, where: {depth: true, magnitude: 30, sigma_px: 0.5}, "
                 "success_rate: {min: 0.5, max: 0.5}}");
  EXPECT_EQ(v.result, Verdict::Result::kPass) << v.measured;
  // 3 of 10 against min 0.3: 3.0 / 10 is not 0.3 in binary, the bound still holds.
  std::vector<EpisodeRow> rows(10);
  for (int i = 0; i < 10; ++i) {
    rows[i].controller = "ibvs";
    rows[i].depth = "true_depth";
    rows[i].outcome = i < 3 ? "converged" : "timeout";
  }
  const std::vector<Verdict> w =
      evaluate({parse_one("{id: r, success_rate: {min: 0.3, max: 0.3}}")}, rows);
  EXPECT_EQ(w[0].result, Verdict::Result::kPass) << w[0].measured;
}

TEST(SpecExpect, MetricBoundsOnEveryValueAndOnTheMean) {
  Verdict v = verdict_of("{id: m, where: {magnitude: {from: 30, to: 150}}, "
                         "metric: max_camera_distance_m, max: 0.5}");
  EXPECT_EQ(v.result, Verdict::Result::kPass) << v.measured;
  v = verdict_of("{id: m, metric: max_camera_distance_m, max: 10}");
  EXPECT_EQ(v.result, Verdict::Result::kFail);
  EXPECT_EQ(v.measured, "max max_camera_distance_m 21 (ibvs magnitude 210 depth true_depth sigma_px 0 "
                        "trial 0); expected every value <= 10");
  v = verdict_of("{id: m, where: {magnitude: [180, 210]}, metric: max_camera_distance_m, "
                 "min: 18, max: 21}");
  EXPECT_EQ(v.result, Verdict::Result::kPass) << v.measured;
  EXPECT_EQ(v.measured, "min max_camera_distance_m 18 (ibvs magnitude 180 depth true_depth sigma_px 0 "
                        "trial 0), max max_camera_distance_m 21 (ibvs magnitude 210 depth true_depth "
                        "sigma_px 0 trial 0); expected every value in 18..21");
  v = verdict_of("{id: m, metric: iterations, min: 11}");
  EXPECT_EQ(v.result, Verdict::Result::kFail);  // 30 deg: 10 iterations
  // Mean of iterations over all magnitudes: (10 + 20 + ... + 70) / 7 = 40.
  v = verdict_of("{id: m, metric: iterations, mean: {min: 40, max: 40}}");
  EXPECT_EQ(v.result, Verdict::Result::kPass) << v.measured;
  EXPECT_EQ(v.measured, "mean iterations 40 over 56 (expected in 40..40)");
  v = verdict_of("{id: m, metric: iterations, mean: {max: 39.9}}");
  EXPECT_EQ(v.result, Verdict::Result::kFail);
  // sigma_px as a list selects those cells only; final_error_px is sigma in the synthetic rows.
  v = verdict_of("{id: m, where: {sigma_px: [0.5]}, metric: final_error_px, min: 0.5, max: 0.5}");
  EXPECT_EQ(v.result, Verdict::Result::kPass) << v.measured;
  EXPECT_EQ(v.selected, 28);
  // A non-finite metric never satisfies a bound.
  std::vector<EpisodeRow> rows = synthetic_rows();
  rows[3].iterations = std::nan("");
  const std::vector<Verdict> w =
      evaluate({parse_one("{id: m, metric: iterations, max: 1000}")}, rows);
  EXPECT_EQ(w[0].result, Verdict::Result::kFail);
  EXPECT_NE(w[0].measured.find("max iterations .nan"), std::string::npos) << w[0].measured;
}

TEST(SpecExpect, KnownDifferencesAreEvaluatedButNeverFail) {
  Verdict v = verdict_of("{id: k, where: {depth: true, magnitude: 180}, outcome: success, "
                         "status: known_difference, reason: the paper says it converges}");
  EXPECT_EQ(v.result, Verdict::Result::kKnownDifference);
  EXPECT_STREQ(v.verdict(), "known_difference");
  EXPECT_FALSE(v.held);
  EXPECT_FALSE(v.fails_run());
  EXPECT_EQ(v.status, "known_difference");
  v = verdict_of("{id: k, where: {depth: true, magnitude: 30, sigma_px: 0}, outcome: success, "
                 "status: known_difference, reason: now reproduces}");
  EXPECT_EQ(v.result, Verdict::Result::kKnownDifference);
  EXPECT_TRUE(v.held);  // a known difference that holds: worth telling the reader
}

TEST(SpecExpect, EmptySelectionIsASpecErrorWithThePositionOfWhere) {
  // The spec's grid holds magnitude 60, but these results do not (e.g. an incomplete run).
  const Expectation e = parse_one("id: empty\n    where: {magnitude: 60, depth: goal}\n"
                                  "    outcome: success");
  std::vector<EpisodeRow> rows = synthetic_rows();
  rows.erase(std::remove_if(rows.begin(), rows.end(),
                            [](const EpisodeRow& r) { return r.magnitude == 60; }),
             rows.end());
  const std::vector<Verdict> v = evaluate({e}, rows);
  EXPECT_EQ(v[0].result, Verdict::Result::kEmptySelection);
  EXPECT_STREQ(v[0].verdict(), "empty_selection");
  EXPECT_EQ(v[0].selected, 0);
  EXPECT_FALSE(v[0].held);
  // Line 8 of the generated spec, column 12 (after "    where: ").
  EXPECT_EQ(v[0].error, "x.yaml:8:12: expect 'empty': the selection matches no episode "
                        "(expected a where: that selects episodes)");
  // A selection the spec's own grid cannot satisfy is refused when parsing, before any run.
  const ParseResult r = parse_spec_string(
      "name: e\ntask: {magnitudes: [30]}\ncontrollers: [ibvs]\nexpect:\n"
      "  - {id: a, where: {magnitude: 45}, outcome: success}\n", "y.yaml");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].str(), "y.yaml:5:32: expect[0].where.magnitude: magnitude 45 is not on "
                               "task.magnitudes (expected one of: 30)");
}

}  // namespace
}  // namespace vs::spec
