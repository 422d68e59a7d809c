// Control laws from outside the core, named by a spec's controllers entries (`plugin:`), loaded
// at the edge: the core only ever sees a ControllerMaker in the sweep's setup.
#pragma once

#include <string>
#include <vector>

#include "results/manifest.h"
#include "spec/spec.h"
#include "sweep/sweep.h"

namespace vs::cli {

// Loads the law of every entry of `s` that is not a registered law (a relative path is
// relative to the folder of `spec_path`) and builds one controller with the entry's options,
// so that a library that is not a plugin, a plugin built for another ABI, or options the law
// refuses are errors before anything runs. Each error is one line,
// "file:line:column: controllers[i].key: message", in `errors`. The loaded laws are kept for
// bind_external_laws until the process exits.
bool load_external_laws(const spec::Spec& s, const std::string& spec_path,
                        std::vector<std::string>* errors);

// Gives each such entry of `plan` (made from `s`) its ControllerMaker; load_external_laws(s)
// must have succeeded.
void bind_external_laws(const spec::Spec& s, SweepPlan* plan);

// The code of each `plugin:` entry of `s` (the bytes of its shared library, as loaded), for the
// spec's hash; load_external_laws(s) must have succeeded.
std::vector<LawCode> plugin_law_code(const spec::Spec& s);

}  // namespace vs::cli
