// The `python:` entries of a spec (docs/EXTENDING.md): their classes are imported, and one
// instance of each built and reset, before anything runs; the sweep builds them through the
// embedded interpreter (cli/python_bridge/). A spec without such entries never starts Python.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "python_law.h"
#include "results/manifest.h"
#include "spec/spec.h"
#include "sweep/sweep.h"

namespace vs::cli {

// Hands vsrun's interrupt flag and signal (set by its SIGINT/SIGTERM handlers) to the Python
// bridge, which ends vsrun when a law does not return in time after an interrupt (with the
// staging folders removed). Call once, before any spec is read.
void watch_python_interrupts(const std::atomic<bool>* stop, const std::atomic<int>* signal);

// What runs for the `python:` entry `e` of the spec at `spec_path`: relative paths are the
// spec file's folder's, for an entry written in the file and one given with --set alike.
python::LawSource python_source(const spec::ControllerEntry& e, const std::string& spec_path);

// One message per `python:` entry that cannot be used, as spec errors are written: a class
// that cannot be imported at "spec.yaml:5:5: controllers[1].python: ...", an instance that
// raises in __init__(options) or in reset(goal) on `goal` at "...: controllers[1].options: ...".
// `setup` is make_setup(s) (the options each entry gets). Remembers each entry's source for
// bind_python_laws and python_law_code.
std::vector<std::string> check_python_laws(const spec::Spec& s, const std::string& spec_path,
                                           const SweepSetup& setup, const Goal& goal);

// Binds each `python:` entry of `s` in plan->setup.controllers to its class;
// check_python_laws(s) must have succeeded.
void bind_python_laws(const spec::Spec& s, SweepPlan* plan);

// The code of each `python:` entry of `s` (the file of the module defining its class), for the
// spec's hash; check_python_laws(s) must have succeeded.
std::vector<LawCode> python_law_code(const spec::Spec& s);

}  // namespace vs::cli
