// Spec errors as a table: spec text -> the one expected "file:line:column: key: message"
// (read in-process, no vsrun per case). Each case names the defect it guards.
#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>
#include <string>
#include <vector>

#include "spec_parse_helpers.h"

namespace vs {
namespace {

using spec::test::all_errors;
using spec::test::one_error;
using spec::test::parse_ok;

struct ErrorCase {
  const char* what;
  const char* spec;      // a spec named t.yaml
  const char* expected;  // its one error, as SpecError::str() writes it
};

const char* const kTask = "task: {kind: optical_axis_rotation, magnitudes: [30]}\n";

const ErrorCase kCases[] = {
    // A step below the 12 significant digits a range keeps gave 30 ten times (each episode run
    // and counted ten times, a resolved spec that failed validation).
    {"range values that repeat after rounding",
     "name: t\n"
     "task: {kind: optical_axis_rotation, magnitudes: {from: 30, to: 30.0000000001, step: 1e-11}}\n"
     "controllers: [ibvs]\n",
     "t.yaml:2:85: task.magnitudes.step: step 1e-11 gives the value 30 twice (values 0 and 1, "
     "rounded to 12 significant digits) (expected a step that keeps every value distinct at 12 "
     "significant digits)"},
    {"a noise grid that repeats after rounding",
     "name: t\ncontrollers: [ibvs]\nnoise: {sigma_px: {from: 0.1, to: 0.1000000001, step: 1e-13}}\n",
     "t.yaml:3:55: noise.sigma_px.step: step 1e-13 gives the value 0.1 twice (values 0 and 1, "
     "rounded to 12 significant digits) (expected a step that keeps every value distinct at 12 "
     "significant digits)"},
    // The paper's square on the work cell: its dots must be found at the goal, as a target's
    // own points' are (1e-9 m: every episode feature_lost).
    {"dots of the default square too small to find",
     "name: t\ncontrollers: [ibvs]\nplant: {kind: puma560, dot_radius_m: 1e-9}\n",
     "t.yaml:3:38: plant.dot_radius_m: at the goal the rendered camera does not find one dot per "
     "point: dots of radius 1e-09 m merge in the image or are too small to segment (expected "
     "dots some pixels wide and apart at the goal (plant.dot_radius_m, the target's size and "
     "depth))"},
    // The steps per frame are counted as the plant counts them, round(frame / step), and the
    // error is at the key the spec writes.
    {"more physics steps per frame than the limit",
     "name: t\ncontrollers: [ibvs]\nplant: {kind: puma560, physics_dt_s: 3.3e-7}\n",
     "t.yaml:3:38: plant.physics_dt_s: a frame of 0.03333333333333333 s is 101010 physics steps "
     "of 3.3e-07 s (expected at most 100000 physics steps per frame (round(frame_period_s / "
     "physics_dt_s)))"},
    {"a frame period that is no frame, at its own key",
     "name: t\ncontrollers: [ibvs]\nplant: {kind: puma560, frame_period_s: 1e308}\n",
     "t.yaml:3:40: plant.frame_period_s: a frame of 1e+308 s is more than 10^15 physics steps "
     "of 0.001 s (expected at most 100000 physics steps per frame (round(frame_period_s / "
     "physics_dt_s)))"},
    {"a physics step longer than the frame, at the frame period written",
     "name: t\ncontrollers: [ibvs]\nplant: {kind: puma560, frame_period_s: 1e-4}\n",
     "t.yaml:3:40: plant.frame_period_s: the physics step 0.001 s is longer than a frame "
     "(0.0001 s) (expected physics_dt_s <= frame_period_s)"},
};

class SpecErrorTable : public ::testing::TestWithParam<ErrorCase> {};

// Each case named for its defect in the test's name (and in a failure's).
std::string case_name(const ::testing::TestParamInfo<ErrorCase>& info) {
  std::string n;
  for (const char* c = info.param.what; *c; ++c) n += std::isalnum(static_cast<unsigned char>(*c)) ? *c : '_';
  return n;
}

TEST_P(SpecErrorTable, OneErrorAtItsPlace) {
  const ErrorCase& c = GetParam();
  std::string text = c.spec;
  if (text.find("task:") == std::string::npos) text += kTask;
  EXPECT_EQ(one_error(text), c.expected) << c.what;
}

INSTANTIATE_TEST_SUITE_P(Cases, SpecErrorTable, ::testing::ValuesIn(kCases), case_name);

// 100000 physics steps per frame is the limit itself: round(frame / step), as the plant takes
// them (3.3333333e-7 s was refused as "100000 physics steps per frame (expected at most 100000)").
TEST(SpecErrorTableLimits, ExactlyTheMostPhysicsStepsPerFrameIsAccepted) {
  parse_ok(std::string("name: t\ncontrollers: [ibvs]\nplant: {kind: puma560, physics_dt_s: "
                       "3.3333333e-7}\n") + kTask);
}

// A spec of unknown keys (a 4 MiB one took 5 s): the first errors in file order, each with its
// did-you-mean, and the count of all the others, which are only counted.
TEST(SpecErrorTableLimits, ManyUnknownKeysReportTheFirstAndCountTheRest) {
  std::string text = std::string("name: t\ncontrollers: [ibvs]\n") + kTask + "nmae: x\n";
  int keys = 0;
  while (keys < 5000) {
    char line[64];
    std::snprintf(line, sizeof line, "unknown_key_%07d_xxxxxxxxxxxxxxxxxxxx: 1\n", keys++);
    text += line;
  }
  const spec::ParseResult r = spec::parse_spec_string(text, "t.yaml");
  ASSERT_EQ(r.errors.size(), 51u) << all_errors(r);
  EXPECT_EQ(r.errors[0].str().substr(0, 58),
            "t.yaml:4:1: nmae: unknown key 'nmae', did you mean 'name'?");
  EXPECT_EQ(r.errors[1].str().substr(0, 61),
            "t.yaml:5:1: unknown_key_0000000_xxxxxxxxxxxxxxxxxxxx: unknown");
  EXPECT_EQ(r.errors[49].key_path, "unknown_key_0000048_xxxxxxxxxxxxxxxxxxxx");
  EXPECT_EQ(r.errors[50].str(),
            "t.yaml: ... and " + std::to_string(keys + 1 - 50) + " more errors");
  // A key a --set writes sorts after the file's errors: counted with them.
  const spec::ParseResult s = spec::parse_spec_string(text, "t.yaml", {"nmea=1"});
  EXPECT_EQ(s.errors.back().str(),
            "t.yaml: ... and " + std::to_string(keys + 2 - 50) + " more errors");
}

}  // namespace
}  // namespace vs
