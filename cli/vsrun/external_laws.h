// Control laws from outside the core, named by a spec's controllers entries (`plugin:`), loaded
// at the edge: the core only ever sees a ControllerMaker in the sweep's setup.
#pragma once

#include <string>
#include <vector>

#include "results/manifest.h"
#include "spec/spec.h"
#include "sweep/sweep.h"

namespace vs::cli {

// Every check of a spec's laws from outside the core (`python:` and `plugin:` entries) that
// can be made before the sweep, in this order:
//  1. names the code each entry will run, on stderr, before any of it is loaded or imported:
//     the resolved path of its file (a plugin's library, the module file of a Python class;
//     relative paths are the spec file's folder's, also when the entry is given with --set)
//     and that file's sha256, which the manifest's law_code records too;
//  2. with `no_external`, refuses each such entry instead (nothing is loaded);
//  3. loads the plugins (from the descriptor whose bytes were hashed) and builds one
//     controller of each with its options; imports the Python classes and builds and resets
//     one instance of each with its options (check_python_laws).
// Each error is one line, "file:line:column: controllers[i].key: message", in `errors`.
bool check_external_laws(const spec::Spec& s, const std::string& spec_path, bool no_external,
                         std::vector<std::string>* errors);

// Gives each `plugin:` entry of `plan` (made from `s`) its ControllerMaker; check_external_laws(s)
// must have succeeded.
void bind_external_laws(const spec::Spec& s, SweepPlan* plan);

// The code of each `plugin:` entry of `s` (the bytes of its shared library, as loaded), for the
// spec's hash; check_external_laws(s) must have succeeded.
std::vector<LawCode> plugin_law_code(const spec::Spec& s);

}  // namespace vs::cli
