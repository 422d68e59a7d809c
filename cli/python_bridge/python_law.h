// Control laws written in Python (`python: "file.py:Class"` entries, docs/EXTENDING.md), run by
// vsrun through an embedded interpreter. This library is linked by the command line only: the
// core sees a Controller like any other and knows nothing of Python.
//
// Threads and the GIL: every sweep thread owns its own instance of the class (one per entry,
// reset at each episode, as for the C++ laws) and takes the GIL around each call into Python;
// the simulation, sensor and halting rules run outside it, in parallel. See docs/EXTENDING.md
// for the scaling this gives.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "control/controller.h"

namespace vs::python {

// A `python:` entry of a spec.
struct LawSource {
  std::string entry;        // the entry's name (episodes.csv's controller)
  std::string target;       // as written: "path/to/file.py:Class" or "package.module:Class"
  std::string base_dir;     // where relative paths start: the spec file's folder
  std::string where;        // "spec.yaml:12:5", the entry's position, named by every error
  std::string params_json;  // the entry's own `options:` as a JSON object (options.params)
};

// A bug in the law, not a result: an exception other than vsbench.Numerical, a twist that is
// not 6 finite numbers. what() has the entry's position and the Python traceback. vsrun stops
// the run on it (exit 1, nothing written).
class LawError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Imports the entry's class (starting the interpreter on first use). Empty when the class can
// be used, else why not: no such file, module or class, an import that raises, no command().
// vsrun reports it as a spec error (exit 2) before any episode runs.
std::string check_law(const LawSource& src);

// The file of the module that defines the entry's class (a Python source file), "" if the class
// cannot be imported or its module has no file. Its bytes go into the spec's hash.
std::string source_file(const LawSource& src);

// A controller calling a new instance of the class (`__init__(options)`). Throws LawError if
// the constructor raises. Thread-safe (takes the GIL).
std::unique_ptr<Controller> make_law(const LawSource& src, const ControllerOptions& o);

// The interpreter vsrun embeds: $VIRTUAL_ENV's python if set, else the project's .venv, else
// the system's. Empty before the first use.
std::string interpreter_description();

}  // namespace vs::python
