#include "python_laws.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "results/results_dir.h"

namespace fs = std::filesystem;

namespace vs::cli {
namespace {

bool is_python(const spec::ControllerEntry& e) {
  return e.kind == spec::ControllerEntry::Kind::kPython;
}

std::string position(const spec::ControllerEntry& e) {
  return e.source_file + ":" + std::to_string(e.source_line) + ":" + std::to_string(e.source_column);
}

std::mutex g_mutex;
// (spec name, entry name) -> what the entry runs, as check_python_laws found it.
std::map<std::pair<std::string, std::string>, python::LawSource> g_sources;

python::LawSource checked_source(const spec::Spec& s, const spec::ControllerEntry& e) {
  std::lock_guard<std::mutex> lock(g_mutex);
  const auto it = g_sources.find({s.name, e.name});
  if (it == g_sources.end())
    throw std::logic_error("python law of controller '" + e.name + "' not checked");
  return it->second;
}

}  // namespace

void watch_python_interrupts(const std::atomic<bool>* stop, const std::atomic<int>* signal) {
  python::watch_interrupts({stop, signal, &remove_uncommitted_staging});
}

python::LawSource python_source(const spec::ControllerEntry& e, const std::string& spec_path) {
  python::LawSource src;
  src.entry = e.name;
  src.target = e.python;
  std::error_code ec;
  src.base_dir = fs::absolute(spec_path, ec).parent_path().string();
  src.where = position(e);
  src.params_json = e.python_options.empty() ? "{}" : e.python_options;
  return src;
}

std::vector<std::string> check_python_laws(const spec::Spec& s, const std::string& spec_path,
                                           const SweepSetup& setup, const Goal& goal) {
  std::vector<std::string> errors;
  if (!s.is_servo()) return errors;  // the homography study runs no laws
  for (std::size_t i = 0; i < s.servo().controllers.size(); ++i) {
    const spec::ControllerEntry& e = s.servo().controllers[i];
    if (!is_python(e)) continue;
    const python::LawSource src = python_source(e, spec_path);
    const std::string at = position(e) + ": controllers[" + std::to_string(i) + "].";
    if (const std::string why = python::check_law(src); !why.empty()) {
      errors.push_back(at + "python: " + why +
                       " (expected \"path/to/file.py:Class\" or \"package.module:Class\" naming a "
                       "class with command(self, obs, goal))");
      continue;
    }
    // One instance with the entry's options, reset on the grid's goal: a class that refuses
    // them is a spec error now, not a failed run later.
    const std::string why = python::try_law(src, setup.controllers.at(e.name).options, goal);
    if (!why.empty()) {
      errors.push_back(at + "options: the class refuses its options (built with them and reset "
                       "on the goal, as the sweep will): " + why);
      continue;
    }
    std::lock_guard<std::mutex> lock(g_mutex);
    g_sources[{s.name, e.name}] = src;
  }
  return errors;
}

void bind_python_laws(const spec::Spec& s, SweepPlan* plan) {
  for (const spec::ControllerEntry& e : s.servo().controllers) {
    if (!is_python(e)) continue;
    ControllerBinding& b = plan->setup.controllers.at(e.name);
    b.make = [src = checked_source(s, e)](const ControllerOptions& o, std::string*) {
      return python::make_law(src, o);  // a law that fails throws python::LawError
    };
  }
}

std::vector<LawCode> python_law_code(const spec::Spec& s) {
  std::vector<LawCode> code;
  for (const spec::ControllerEntry& e : s.servo().controllers) {
    if (!is_python(e)) continue;
    LawCode c{e.name, python::source_file(checked_source(s, e)), ""};
    std::ifstream f(c.file, std::ios::binary);
    std::ostringstream bytes;
    if (!c.file.empty() && f) bytes << f.rdbuf();
    // A class whose module has no file (built into the interpreter): its name is all there is.
    c.sha256 = sha256_hex(c.file.empty() ? "python " + e.python : bytes.str());
    code.push_back(std::move(c));
  }
  return code;
}

}  // namespace vs::cli
