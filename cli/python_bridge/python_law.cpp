#include "python_law.h"

#include <pybind11/embed.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <thread>
#include <vector>

#include "control/depth_estimate.h"
#include "episode/episode.h"
#include "spec/did_you_mean.h"

namespace py = pybind11;

namespace vs::python {
namespace {

// What the C++ side uses of vsbench._bridge (python/vsbench/_bridge.py). Made once, never
// destroyed: the interpreter lives until the process exits (finalizing it under numpy is not
// supported and would gain nothing).
struct Bridge {
  py::object load_class, make_options, format_exception, locate, goal_cls, obs_cls, numerical;
};

std::once_flag g_once;
Bridge* g_bridge = nullptr;
std::string g_error;        // why the interpreter or vsbench could not be started
std::string g_description;  // "python 3.11.2 (/path/.venv/bin/python, the project's .venv)"
std::thread::id g_main_thread;
InterruptWatch g_watch;

bool stopping() { return g_watch.stop && g_watch.stop->load(std::memory_order_relaxed); }

// The python whose environment (site-packages: numpy, vsbench, the user's packages) the
// embedded interpreter takes, and why that one: the caller's (vsbench.run sets VSBENCH_PYTHON),
// an activated virtual environment, or the project's .venv. Empty: the system's default.
std::string environment_python(std::string* why) {
  namespace fs = std::filesystem;
  if (const char* p = std::getenv("VSBENCH_PYTHON"); p && *p && fs::exists(p)) {
    *why = "$VSBENCH_PYTHON";
    return p;
  }
  if (const char* v = std::getenv("VIRTUAL_ENV"); v && *v && fs::exists(fs::path(v) / "bin/python")) {
    *why = "the activated virtual environment ($VIRTUAL_ENV)";
    return (fs::path(v) / "bin/python").string();
  }
  const fs::path venv = fs::path(VS_SOURCE_DIR) / ".venv/bin/python";
  *why = fs::exists(venv) ? "the project's .venv" : "the system's Python: no $VSBENCH_PYTHON, "
                                                    "$VIRTUAL_ENV or project .venv";
  return fs::exists(venv) ? venv.string() : std::string();
}

// How to make vsrun use another interpreter, for messages about the one it used.
const char* kChooseAnother =
    "to use another environment, set VSBENCH_PYTHON to its python (vsbench.run does: the "
    "calling interpreter) or activate it (VIRTUAL_ENV); it must be of the Python version vsrun "
    "embeds";

std::string str_of(const py::handle& h) {
  try {
    return py::str(h).cast<std::string>();
  } catch (...) {
    return "<unprintable>";
  }
}

// ---- What each thread is doing in a law, for the crash line, the interrupt and the refusals.

// One thread's current call into a law, written before the call: a signal handler prints
// `text` with write(2) only, the interrupt watchdog reads it under `mutex`.
struct CallSlot {
  std::mutex mutex;
  std::atomic<bool> active{false};
  unsigned long py_thread = 0;  // PyThread_get_thread_ident(), for PyThreadState_SetAsyncExc
  char text[1024] = "";
  std::size_t length = 0;
};

std::mutex g_slots_mutex;
std::vector<CallSlot*> g_slots;      // every thread's that has called a law and not ended
thread_local CallSlot* t_slot = nullptr;  // trivially destructible: read by signal handlers

// Owns the calling thread's slot; unregisters it when the thread ends.
struct SlotOwner {
  CallSlot* slot = nullptr;
  CallSlot& get() {
    if (!slot) {
      slot = new CallSlot;
      slot->py_thread = PyThread_get_thread_ident();
      std::lock_guard<std::mutex> lock(g_slots_mutex);
      g_slots.push_back(slot);
      t_slot = slot;
    }
    return *slot;
  }
  ~SlotOwner() {
    if (!slot) return;
    {
      std::lock_guard<std::mutex> lock(g_slots_mutex);
      g_slots.erase(std::find(g_slots.begin(), g_slots.end(), slot));
    }
    t_slot = nullptr;
    delete slot;
  }
};
thread_local SlotOwner t_owner;

// Marks the calling thread as inside the law `what` for the scope.
class LawCall {
 public:
  explicit LawCall(const std::string& what) : slot_(t_owner.get()) {
    std::lock_guard<std::mutex> lock(slot_.mutex);
    slot_.length = std::min(what.size(), sizeof slot_.text - 1);
    std::memcpy(slot_.text, what.data(), slot_.length);
    slot_.text[slot_.length] = '\0';
    slot_.active.store(true);
  }
  ~LawCall() { slot_.active.store(false); }
  LawCall(const LawCall&) = delete;
  LawCall& operator=(const LawCall&) = delete;

 private:
  CallSlot& slot_;
};

// The law the calling thread is in, for os._exit's refusal (_bridge.py).
std::string current_law() {
  CallSlot* s = t_slot;
  if (!s || !s->active.load()) return "a Python law";
  std::lock_guard<std::mutex> lock(s->mutex);
  return std::string(s->text, s->length);
}

// The descriptions of the calls in progress, one per line.
std::string calls_in_progress() {
  std::string all;
  std::lock_guard<std::mutex> lock(g_slots_mutex);
  for (CallSlot* s : g_slots) {
    if (!s->active.load()) continue;
    std::lock_guard<std::mutex> slot_lock(s->mutex);
    all += (all.empty() ? "" : "\n  ") + std::string(s->text, s->length);
  }
  return all;
}

// ---- A crash inside a law: one line naming it, then the signal's default action.

constexpr int kCrashSignals[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};
struct sigaction g_crash_before[sizeof kCrashSignals / sizeof kCrashSignals[0]];

const char* crash_signal_name(int sig) {
  switch (sig) {
    case SIGSEGV: return "SIGSEGV";
    case SIGBUS: return "SIGBUS";
    case SIGFPE: return "SIGFPE";
    case SIGILL: return "SIGILL";
    default: return "SIGABRT";
  }
}

void write_all(const char* s) {
  for (std::size_t n = std::strlen(s); n > 0;) {
    const ssize_t w = ::write(STDERR_FILENO, s, n);
    if (w <= 0) return;
    s += w;
    n -= static_cast<std::size_t>(w);
  }
}

// Async-signal-safe: write(2) of preformatted text, sigaction, raise.
extern "C" void on_crash(int sig) {
  const CallSlot* s = t_slot;
  if (s && s->active.load(std::memory_order_relaxed)) {
    write_all("vsrun: ");
    write_all(s->text);
    write_all(": the law crashed (");
    write_all(crash_signal_name(sig));
    write_all("); vsrun dies with it, no results written\n");
  }
  for (std::size_t i = 0; i < sizeof kCrashSignals / sizeof kCrashSignals[0]; ++i)
    if (kCrashSignals[i] == sig) ::sigaction(sig, &g_crash_before[i], nullptr);
  ::raise(sig);
}

void install_crash_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_crash;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_NODEFER;
  for (std::size_t i = 0; i < sizeof kCrashSignals / sizeof kCrashSignals[0]; ++i)
    ::sigaction(kCrashSignals[i], &sa, &g_crash_before[i]);
}

// ---- The interrupt: a law that does not return in time ends vsrun.

// Ends vsrun after an interrupt that came while the main thread checked a law (`late`
// false), or that a law did not let through in time (`late`): `calls` names the law.
[[noreturn]] void end_interrupted(const std::string& calls, bool late) {
  static std::atomic<bool> ending{false};  // the watchdog and the main thread may both come
  if (ending.exchange(true))
    for (;;) ::pause();
  const int sig = g_watch.signal && g_watch.signal->load() ? g_watch.signal->load() : SIGINT;
  char grace[32];
  std::snprintf(grace, sizeof grace, "%.1f s", kInterruptGraceS);
  const std::string line =
      "vsrun: interrupted (" + std::string(sig == SIGTERM ? "SIGTERM" : "SIGINT") + ")" +
      (late ? std::string(" inside a Python law that did not return within ") + grace + ":\n  "
            : std::string(": ")) +
      calls + "\nvsrun ends " + (late ? "without it" : "here") + "; no results written" +
      (late ? " (episodes already journaled are kept for --resume)" : "") + "\n";
  write_all(line.c_str());
  if (g_watch.before_exit) g_watch.before_exit();
  ::_exit(128 + sig);
}

// Raises KeyboardInterrupt in every thread inside a law (best effort: the GIL is taken, which a
// law inside C code that holds it never gives back; this thread then waits in vain, and the
// watchdog ends vsrun).
void raise_in_laws() {
  std::vector<unsigned long> threads;
  {
    std::lock_guard<std::mutex> lock(g_slots_mutex);
    for (CallSlot* s : g_slots)
      if (s->active.load()) threads.push_back(s->py_thread);
  }
  if (threads.empty()) return;
  PyGILState_STATE g = PyGILState_Ensure();
  for (unsigned long t : threads) PyThreadState_SetAsyncExc(t, PyExc_KeyboardInterrupt);
  PyGILState_Release(g);
}

// Waits for the interrupt, then gives the laws kInterruptGraceS to return.
void watchdog() {
  using namespace std::chrono;
  constexpr auto kPoll = milliseconds(10);
  while (!stopping()) std::this_thread::sleep_for(kPoll);
  const auto deadline = steady_clock::now() + duration<double>(kInterruptGraceS);
  std::thread(raise_in_laws).detach();
  while (steady_clock::now() < deadline) std::this_thread::sleep_for(kPoll);
  // No call into a law starts after the interrupt: one in progress now has had its time.
  for (;; std::this_thread::sleep_for(kPoll))
    if (const std::string calls = calls_in_progress(); !calls.empty()) end_interrupted(calls, true);
}

// ---- The interpreter.

// `embedded`: vsrun's own interpreter, whose os._exit, os.fork and the like the bridge refuses
// (not a host process's that runs vsbench's C++).
void start_interpreter(bool embedded) {
  py::gil_scoped_acquire gil;
  py::module_ sys = py::module_::import("sys");
  const std::string version = str_of(sys.attr("version"));
  g_description = "python " + version.substr(0, version.find(' ')) + " (" +
                  str_of(sys.attr("executable")) + ", " + g_description + ")";
  try {
    py::module_ m = py::module_::import("vsbench._bridge");
    g_bridge = new Bridge{m.attr("load_class"), m.attr("make_options"), m.attr("format_exception"),
                          m.attr("locate"), m.attr("GOAL"), m.attr("OBSERVATION"),
                          m.attr("NUMERICAL")};
    m.attr("configure")(
        py::cpp_function([](const std::string& word, const std::vector<std::string>& candidates) {
          return spec::did_you_mean(word, candidates);
        }),
        py::cpp_function([] { return current_law(); }), embedded);
    py::module_::import("numpy");
    // pybind11's handle on numpy's C API is a function-local static, set up on first use by
    // importing numpy's C extension. Set up on a sweep thread it deadlocks: the import lets
    // the GIL go and a second thread takes it, then waits on the static's guard holding it.
    // One array made here, on the one thread that starts the interpreter, sets it up first.
    py::array_t<double> first(std::vector<py::ssize_t>{1});
  } catch (py::error_already_set& e) {
    g_bridge = nullptr;
    g_error = "the vsbench Python package cannot be imported by " + g_description + ": " +
              str_of(e.value()) + " (run ./vs setup, or pip install -e python/ in that " +
              "environment; " + kChooseAnother + ")";
  }
}

void start() {
  g_main_thread = std::this_thread::get_id();
  const bool embedded = !Py_IsInitialized();  // false when vsbench's C++ runs inside Python
  if (embedded) {
    PyConfig config;
    PyConfig_InitPythonConfig(&config);
    config.install_signal_handlers = 0;  // SIGINT/SIGTERM stay vsrun's (interrupt, --resume)
    config.parse_argv = 0;
    const std::string python = environment_python(&g_description);
    // The interpreter finds its prefix, and a virtual environment's pyvenv.cfg, from this.
    if (!python.empty()) PyConfig_SetBytesString(&config, &config.program_name, python.c_str());
    try {
      py::initialize_interpreter(&config, 0, nullptr, false);
    } catch (const std::exception& e) {
      g_error = std::string("cannot start the Python interpreter: ") + e.what();
      return;
    }
    install_crash_handlers();
  } else {
    g_description = "the calling interpreter";
  }
  start_interpreter(embedded);
  // The thread that started the interpreter holds the GIL: let the sweep threads have it.
  if (embedded) PyEval_SaveThread();
  if (embedded && g_watch.stop) std::thread(watchdog).detach();
}

bool ready(std::string* why) {
  std::call_once(g_once, start);
  if (g_bridge) return true;
  if (why) *why = g_error;
  return false;
}

// The GIL for one call into Python. A sweep thread keeps its Python thread state for its
// lifetime (created on its first call, deleted when the thread ends), so a call costs two
// atomic handoffs of the GIL, not the creation of a thread state.
class Gil {
 public:
  Gil() {
    if (std::this_thread::get_id() != g_main_thread) keeper_.keep(acquire_);
  }

 private:
  struct Keeper {
    bool kept = false;
    void keep(py::gil_scoped_acquire& g) {
      if (!kept) g.inc_ref();
      kept = true;
    }
    ~Keeper() {
      if (!kept) return;
      py::gil_scoped_acquire g;
      g.dec_ref();
    }
  };
  py::gil_scoped_acquire acquire_;
  static thread_local Keeper keeper_;
};
thread_local Gil::Keeper Gil::keeper_;

py::array_t<double> array_of(const double* data, std::initializer_list<py::ssize_t> shape) {
  py::array_t<double> a{std::vector<py::ssize_t>(shape)};
  std::memcpy(a.mutable_data(), data, static_cast<std::size_t>(a.size()) * sizeof(double));
  return a;
}

// "spec.yaml:5:5: controller 'x' (python: laws/x.py:X)": how every message names the entry.
std::string entry_of(const LawSource& src) {
  return src.where + ": controller '" + src.entry + "' (python: " + src.target + ")";
}

// What the calling thread is running the law for: " in episode (task ..., seed ...)", " while
// tuning DOF wz", or "" outside an episode.
std::string episode_context() {
  const Episode* ep = episode_on_this_thread();
  if (!ep) return "";
  static const char* kDof[6] = {"Tx", "Ty", "Tz", "wx", "wy", "wz"};
  if (ep->tuning_dof >= 0 && ep->tuning_dof < 6)
    return std::string(" while tuning DOF ") + kDof[ep->tuning_dof] + " (gains: auto)";
  char text[320];
  std::snprintf(text, sizeof text,
                " in episode (task %s, magnitude %.12g, depth %s, sigma_px %.12g, trial %d, "
                "seed %llu)",
                ep->task.c_str(), ep->magnitude, depth_name(ep->depth), ep->sigma_px, ep->trial,
                static_cast<unsigned long long>(ep->seed));
  return text;
}

// The text of an exception the law raised: its traceback (the law's frames).
std::string traceback_of(py::error_already_set& e) {
  try {
    return g_bridge->format_exception(e.type(), e.value(), e.trace()).cast<std::string>();
  } catch (...) {
    return e.what();
  }
}

class PythonLaw final : public Controller {
 public:
  PythonLaw(const LawSource& src, const ControllerOptions& o) : src_(src), entry_(entry_of(src)) {
    if (stopping()) return;  // the run is ending: a law never called (command() says numerical)
    Gil gil;
    const Bridge& b = *g_bridge;
    LawCall call(entry_ + " in __init__(options)" + episode_context());
    try {
      py::object cls = b.load_class(src.target, src.base_dir);
      law_ = cls(b.make_options(array_of(o.gains.data(), {6}), o.intrinsics.focal_px,
                                o.intrinsics.u0_px, o.intrinsics.v0_px, src.params_json));
      command_ = law_.attr("command");
      if (py::hasattr(law_, "reset")) reset_ = law_.attr("reset");
    } catch (py::error_already_set& e) {
      law_ = command_ = reset_ = py::object();
      if (!stopping()) throw LawError(failure("__init__(options)", e, episode_context()));
    }
  }

  ~PythonLaw() override {
    if (!law_ && !goal_) return;
    Gil gil;  // the references are dropped with the GIL held
    law_ = py::object();
    command_ = py::object();
    reset_ = py::object();
    goal_ = py::object();
  }

  void reset(const Goal& goal) override {
    context_ = episode_context();
    if (stopping() || !law_) return;
    Gil gil;
    LawCall call(entry_ + " in reset(goal)" + context_);
    try {
      // Features are 2 x N column-major: the same bytes as an (N, 2) row-major array; N the
      // target's points (4 for the paper's square).
      const py::ssize_t points = goal.px.cols();
      py::array_t<double> px = array_of(goal.px.data(), {points, py::ssize_t{2}});
      py::array_t<double> z = array_of(goal.z_m.data(), {points});
      py::array_t<double> n = array_of(goal.normal_goal.data(), {3});
      for (py::array_t<double>* a : {&px, &z, &n}) a->attr("flags").attr("writeable") = false;
      goal_ = g_bridge->goal_cls(px, z, n, goal.distance_m);
      if (reset_) reset_(goal_);
    } catch (py::error_already_set& e) {
      if (!stopping()) throw LawError(failure("reset(goal)", e, context_));
    }
  }

  CommandStatus command(const Observation& obs, const Goal&, Twist* out) override {
    // Interrupted: this episode is discarded, whatever it returns.
    if (stopping() || !law_) return CommandStatus::kNumerical;
    Gil gil;
    const std::string at = context_ + " at iteration " + std::to_string(obs.iteration);
    LawCall call(entry_ + " in command(obs, goal)" + at);
    py::object r;
    try {
      const py::ssize_t points = obs.px.cols();
      r = command_(g_bridge->obs_cls(array_of(obs.px.data(), {points, py::ssize_t{2}}),
                                     array_of(obs.z_hat_m.data(), {points}), obs.d_hat_m,
                                     obs.iteration),
                   goal_);
    } catch (py::error_already_set& e) {
      if (e.matches(g_bridge->numerical) || stopping()) return CommandStatus::kNumerical;
      throw LawError(failure("command(obs, goal)", e, at));
    }
    if (r.is_none()) return CommandStatus::kNumerical;
    auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(r);
    // 6 numbers as a row or a column (a (6, 1) or (1, 6) array, as matrix code gives them).
    const bool six = a && ((a.ndim() == 1 && a.shape(0) == 6) ||
                           (a.ndim() == 2 && a.size() == 6 && (a.shape(0) == 1 || a.shape(1) == 1)));
    if (!six)
      throw LawError(entry_ + ": command(obs, goal) returned " + describe(r) + at +
                     "; expected 6 numbers (Tx, Ty, Tz, wx, wy, wz), or None (or raise "
                     "vsbench.Numerical) when there is no command");
    Twist::Vector6d u;
    std::memcpy(u.data(), a.data(), 6 * sizeof(double));
    if (!u.allFinite())
      throw LawError(entry_ + ": command(obs, goal) returned a non-finite twist " + str_of(r) + at +
                     "; return None (or raise vsbench.Numerical) when there is no command");
    *out = Twist::from(u);
    return CommandStatus::kOk;
  }

 private:
  static std::string describe(const py::handle& r) {
    std::string what = str_of(py::type::handle_of(r).attr("__name__"));
    if (py::hasattr(r, "shape")) what += " of shape " + str_of(r.attr("shape"));
    else if (py::isinstance<py::sequence>(r) && !py::isinstance<py::str>(r))
      what += " of length " + std::to_string(py::len(r));
    return what + " " + str_of(py::repr(r)).substr(0, 200);
  }
  // `at`: where in the episode (" in episode (...) at iteration 7"), "" outside one.
  std::string failure(const std::string& method, py::error_already_set& e,
                      const std::string& at) const {
    return entry_ + ": " + method + " raised an exception" + at + " (a bug in the law, not a " +
           "result; a law with no command returns None or raises vsbench.Numerical):\n" +
           traceback_of(e);
  }

  LawSource src_;
  std::string entry_;
  std::string context_;  // the episode reset() was called for (episode_context())
  py::object law_, command_, reset_, goal_;
};

}  // namespace

void watch_interrupts(const InterruptWatch& w) { g_watch = w; }

std::string locate_law(const LawSource& src) {
  if (!ready(nullptr)) return "";
  Gil gil;
  try {
    return g_bridge->locate(src.target, src.base_dir).cast<std::string>();
  } catch (py::error_already_set&) {
    return "";
  }
}

std::string check_law(const LawSource& src) {
  std::string why;
  if (!ready(&why)) return why;
  Gil gil;
  const std::string entry = entry_of(src);
  if (stopping()) end_interrupted(entry + " before importing it", false);
  LawCall call(entry + " while importing it");
  try {
    g_bridge->load_class(src.target, src.base_dir);
    return "";
  } catch (py::error_already_set& e) {
    if (stopping()) end_interrupted(entry + " while importing it", false);
    // load_class raises LawSourceError with the reason; a failed import also names the
    // interpreter that tried it.
    const std::string reason = str_of(e.value());
    if (reason.rfind("importing '", 0) != 0) return reason;
    return reason + "\n(imported by " + g_description + "; " + kChooseAnother + ")";
  }
}

std::string try_law(const LawSource& src, const ControllerOptions& o, const Goal& goal) {
  try {
    std::unique_ptr<Controller> law = make_law(src, o);
    law->reset(goal);
  } catch (const LawError& e) {
    if (stopping()) end_interrupted(entry_of(src) + " while trying its options", false);
    return e.what();
  }
  if (stopping()) end_interrupted(entry_of(src) + " while trying its options", false);
  return "";
}

std::string source_file(const LawSource& src) {
  if (!ready(nullptr)) return "";
  Gil gil;
  try {
    return py::module_::import("vsbench._bridge").attr("source_file")(src.target, src.base_dir)
        .cast<std::string>();
  } catch (py::error_already_set&) {
    return "";
  }
}

std::unique_ptr<Controller> make_law(const LawSource& src, const ControllerOptions& o) {
  std::string why;
  if (!ready(&why)) throw LawError(src.where + ": " + why);
  return std::make_unique<PythonLaw>(src, o);
}

std::string interpreter_description() { return g_description; }

}  // namespace vs::python
