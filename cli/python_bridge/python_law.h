// Control laws written in Python (`python: "file.py:Class"` entries, docs/EXTENDING.md), run by
// vsrun through an embedded interpreter. This library is linked by the command line only: the
// core sees a Controller like any other and knows nothing of Python.
//
// Threads and the GIL: every sweep thread owns its own instance of the class (one per entry,
// reset at each episode, as for the C++ laws) and takes the GIL around each call into Python;
// the simulation, sensor and halting rules run outside it, in parallel. See docs/EXTENDING.md
// for the scaling this gives.
//
// Every call into a law is described beforehand, per thread, in a buffer (the entry, the
// method, the episode or the gain tuning's DOF, the iteration): a crash inside the law
// (SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT) prints it as one line before vsrun dies, an
// interrupt that the law does not let through names it, and so do the refusals of os._exit,
// os.fork and the like, which the embedded interpreter raises instead of running.
#pragma once

#include <atomic>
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
// not 6 finite numbers. what() has the entry's position, the method, the episode (or the DOF
// being tuned), the iteration and the Python traceback. vsrun stops the run on it (exit 1,
// nothing written).
class LawError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// vsrun's interrupt as the bridge needs it: the flag its SIGINT/SIGTERM handlers set, the
// signal that set it, and what to remove before ending the process.
struct InterruptWatch {
  const std::atomic<bool>* stop = nullptr;
  const std::atomic<int>* signal = nullptr;
  void (*before_exit)() = nullptr;  // e.g. remove the staging folders
};

// How long a law's call may go on after an interrupt before vsrun ends without it.
inline constexpr double kInterruptGraceS = 0.3;

// From the interpreter's start on, once *w.stop is set: a call into a law that would start is
// not made (the run is ending and discards what it would give); a call in progress gets
// KeyboardInterrupt raised in its thread (best effort: it does not break time.sleep or a C
// call); and a call that has not returned kInterruptGraceS after the interrupt ends vsrun
// (w.before_exit, then exit 128 + the signal) with one line naming the law and the call.
// Call before the first Python law is used.
void watch_interrupts(const InterruptWatch& w);

// The file that defines the module of the entry's class, found without running any of the
// spec's code (the module form may start the interpreter to search its sys.path); "" if none
// is found (check_law then says why).
std::string locate_law(const LawSource& src);

// Imports the entry's class (starting the interpreter on first use). Empty when the class can
// be used, else why not: no such file, module or class (with a did-you-mean), an import that
// raises (with the interpreter and environment used, and how to choose another), no
// command(). vsrun reports it as a spec error (exit 2) before any episode runs.
std::string check_law(const LawSource& src);

// Builds one instance of the class with `o` and calls its reset(goal): "" if both return,
// else the exception with its traceback (vsrun reports it as a spec error at the entry's
// options). check_law(src) must have succeeded.
std::string try_law(const LawSource& src, const ControllerOptions& o, const Goal& goal);

// The file of the module that defines the entry's class (a Python source file), "" if the class
// cannot be imported or its module has no file. Its bytes go into the spec's hash.
std::string source_file(const LawSource& src);

// A controller calling a new instance of the class (`__init__(options)`). Throws LawError if
// the constructor raises. Thread-safe (takes the GIL).
std::unique_ptr<Controller> make_law(const LawSource& src, const ControllerOptions& o);

// The interpreter vsrun embeds and why that one: "python 3.11.2 (/path/.venv/bin/python, the
// project's .venv)". Empty before the first use.
std::string interpreter_description();

}  // namespace vs::python
