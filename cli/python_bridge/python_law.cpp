#include "python_law.h"

#include <pybind11/embed.h>
#include <pybind11/numpy.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <thread>

namespace py = pybind11;

namespace vs::python {
namespace {

// What the C++ side uses of vsbench._bridge (python/vsbench/_bridge.py). Made once, never
// destroyed: the interpreter lives until the process exits (finalizing it under numpy is not
// supported and would gain nothing).
struct Bridge {
  py::object load_class, make_options, format_exception, goal_cls, obs_cls, numerical;
};

std::once_flag g_once;
Bridge* g_bridge = nullptr;
std::string g_error;        // why the interpreter or vsbench could not be started
std::string g_description;  // "python 3.11.2 (/path/.venv/bin/python)"
std::thread::id g_main_thread;

// The python whose environment (site-packages: numpy, vsbench, the user's packages) the
// embedded interpreter takes: the caller's (vsbench.run sets VSBENCH_PYTHON), an activated
// virtual environment, or the project's .venv. Empty: the system's default.
std::string environment_python() {
  namespace fs = std::filesystem;
  if (const char* p = std::getenv("VSBENCH_PYTHON"); p && *p && fs::exists(p)) return p;
  if (const char* v = std::getenv("VIRTUAL_ENV"); v && *v && fs::exists(fs::path(v) / "bin/python"))
    return (fs::path(v) / "bin/python").string();
  const fs::path venv = fs::path(VS_SOURCE_DIR) / ".venv/bin/python";
  return fs::exists(venv) ? venv.string() : std::string();
}

std::string str_of(const py::handle& h) {
  try {
    return py::str(h).cast<std::string>();
  } catch (...) {
    return "<unprintable>";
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
    const std::string python = environment_python();
    // The interpreter finds its prefix, and a virtual environment's pyvenv.cfg, from this.
    if (!python.empty()) PyConfig_SetBytesString(&config, &config.program_name, python.c_str());
    try {
      py::initialize_interpreter(&config, 0, nullptr, false);
    } catch (const std::exception& e) {
      g_error = std::string("cannot start the Python interpreter: ") + e.what();
      return;
    }
  }
  {
    py::gil_scoped_acquire gil;
    py::module_ sys = py::module_::import("sys");
    g_description = "python " + str_of(sys.attr("version")).substr(0, str_of(sys.attr("version")).find(' ')) +
                    " (" + str_of(sys.attr("executable")) + ")";
    try {
      py::module_ m = py::module_::import("vsbench._bridge");
      g_bridge = new Bridge{m.attr("load_class"), m.attr("make_options"), m.attr("format_exception"),
                            m.attr("GOAL"), m.attr("OBSERVATION"), m.attr("NUMERICAL")};
      py::module_::import("numpy");
      // pybind11's handle on numpy's C API is a function-local static, set up on first use by
      // importing numpy's C extension. Set up on a sweep thread it deadlocks: the import lets
      // the GIL go and a second thread takes it, then waits on the static's guard holding it.
      // One array made here, on the one thread that starts the interpreter, sets it up first.
      py::array_t<double> first(std::vector<py::ssize_t>{1});
    } catch (py::error_already_set& e) {
      g_error = "the vsbench Python package cannot be imported by " + g_description + ": " +
                str_of(e.value()) + " (run ./vs setup, or pip install -e python/ in that environment)";
    }
  }
  // The thread that started the interpreter holds the GIL: let the sweep threads have it.
  if (embedded) PyEval_SaveThread();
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

class PythonLaw final : public Controller {
 public:
  PythonLaw(const LawSource& src, const ControllerOptions& o) : src_(src) {
    Gil gil;
    const Bridge& b = *g_bridge;
    try {
      py::object cls = b.load_class(src.target, src.base_dir);
      law_ = cls(b.make_options(array_of(o.gains.data(), {6}), o.intrinsics.focal_px,
                                o.intrinsics.u0_px, o.intrinsics.v0_px, src.params_json));
      command_ = law_.attr("command");
      if (py::hasattr(law_, "reset")) reset_ = law_.attr("reset");
    } catch (py::error_already_set& e) {
      throw LawError(failure("__init__(options)", e));
    }
  }

  ~PythonLaw() override {
    Gil gil;  // the references are dropped with the GIL held
    law_ = py::object();
    command_ = py::object();
    reset_ = py::object();
    goal_ = py::object();
  }

  void reset(const Goal& goal) override {
    Gil gil;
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
      throw LawError(failure("reset(goal)", e));
    }
  }

  CommandStatus command(const Observation& obs, const Goal&, Twist* out) override {
    Gil gil;
    py::object r;
    try {
      const py::ssize_t points = obs.px.cols();
      r = command_(g_bridge->obs_cls(array_of(obs.px.data(), {points, py::ssize_t{2}}),
                                     array_of(obs.z_hat_m.data(), {points}), obs.d_hat_m,
                                     obs.iteration),
                   goal_);
    } catch (py::error_already_set& e) {
      if (e.matches(g_bridge->numerical)) return CommandStatus::kNumerical;
      throw LawError(failure("command(obs, goal)", e));
    }
    if (r.is_none()) return CommandStatus::kNumerical;
    auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(r);
    if (!a || a.ndim() != 1 || a.shape(0) != 6)
      throw LawError(prefix() + "command(obs, goal) returned " + describe(r) +
                     "; expected 6 numbers (Tx, Ty, Tz, wx, wy, wz), or None (or raise "
                     "vsbench.Numerical) when there is no command");
    Twist::Vector6d u;
    std::memcpy(u.data(), a.data(), 6 * sizeof(double));
    if (!u.allFinite())
      throw LawError(prefix() + "command(obs, goal) returned a non-finite twist " + str_of(r) +
                     " at iteration " + std::to_string(obs.iteration) +
                     "; return None (or raise vsbench.Numerical) when there is no command");
    *out = Twist::from(u);
    return CommandStatus::kOk;
  }

 private:
  std::string prefix() const {
    return src_.where + ": controller '" + src_.entry + "' (python: " + src_.target + "): ";
  }
  static std::string describe(const py::handle& r) {
    std::string what = str_of(py::type::handle_of(r).attr("__name__"));
    if (py::hasattr(r, "shape")) what += " of shape " + str_of(r.attr("shape"));
    else if (py::isinstance<py::sequence>(r) && !py::isinstance<py::str>(r))
      what += " of length " + std::to_string(py::len(r));
    return what + " " + str_of(py::repr(r)).substr(0, 200);
  }
  std::string failure(const std::string& method, py::error_already_set& e) const {
    std::string tb;
    try {
      tb = g_bridge->format_exception(e.type(), e.value(), e.trace()).cast<std::string>();
    } catch (...) {
      tb = e.what();
    }
    return prefix() + method + " raised an exception (a bug in the law, not a result; a law "
           "with no command returns None or raises vsbench.Numerical):\n" + tb;
  }

  LawSource src_;
  py::object law_, command_, reset_, goal_;
};

}  // namespace

std::string check_law(const LawSource& src) {
  std::string why;
  if (!ready(&why)) return why;
  Gil gil;
  try {
    g_bridge->load_class(src.target, src.base_dir);
    return "";
  } catch (py::error_already_set& e) {
    return str_of(e.value());  // load_class raises LawSourceError with the reason
  }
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
