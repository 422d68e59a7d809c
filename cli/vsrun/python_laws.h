// The `python:` entries of a spec (docs/EXTENDING.md): their classes are imported before
// anything runs, and the sweep builds them through the embedded interpreter
// (cli/python_bridge/). A spec without such entries never starts Python.
#pragma once

#include <string>
#include <vector>

#include "results/manifest.h"
#include "spec/spec.h"
#include "sweep/sweep.h"

namespace vs::cli {

// One message per `python:` entry whose class cannot be used, as spec errors are written:
// "spec.yaml:5:5: controllers[1].python: 'laws/x.py' has no class 'X' (...)".
std::vector<std::string> check_python_laws(const spec::Spec& s);

// Binds each `python:` entry of `s` in plan->setup.controllers to its class.
void bind_python_laws(const spec::Spec& s, SweepPlan* plan);

// The code of each `python:` entry of `s` (the file of the module defining its class), for the
// spec's hash; check_python_laws(s) must have succeeded.
std::vector<LawCode> python_law_code(const spec::Spec& s);

}  // namespace vs::cli
