#pragma once

#include "run.h"
#include "spec/spec.h"

namespace vs::cli {

// Runs a `study: homography` spec into results/<name>/ (homography.csv, summary.csv,
// manifest.json). Exit code as run_one.
int run_homography_study_spec(const spec::Spec& s, const RunArgs& args);

}  // namespace vs::cli
