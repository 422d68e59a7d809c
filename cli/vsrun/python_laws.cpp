#include "python_laws.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "python_law.h"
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

python::LawSource source_of(const spec::ControllerEntry& e) {
  python::LawSource src;
  src.entry = e.name;
  src.target = e.python;
  // Relative paths are the spec file's; an entry given by --set is the current folder's.
  std::error_code ec;
  const bool from_file = !e.source_file.empty() && e.source_file != "--set" && fs::exists(e.source_file, ec);
  src.base_dir = from_file ? fs::absolute(e.source_file, ec).parent_path().string()
                           : fs::current_path(ec).string();
  src.where = position(e);
  src.params_json = e.python_options.empty() ? "{}" : e.python_options;
  return src;
}

}  // namespace

std::vector<std::string> check_python_laws(const spec::Spec& s) {
  std::vector<std::string> errors;
  if (!s.is_servo()) return errors;  // the homography study runs no laws
  for (std::size_t i = 0; i < s.servo().controllers.size(); ++i) {
    const spec::ControllerEntry& e = s.servo().controllers[i];
    if (!is_python(e)) continue;
    const std::string why = python::check_law(source_of(e));
    if (!why.empty())
      errors.push_back(position(e) + ": controllers[" + std::to_string(i) + "].python: " + why +
                       " (expected \"path/to/file.py:Class\" or \"package.module:Class\" naming a "
                       "class with command(self, obs, goal))");
  }
  return errors;
}

void bind_python_laws(const spec::Spec& s, SweepPlan* plan) {
  for (const spec::ControllerEntry& e : s.servo().controllers) {
    if (!is_python(e)) continue;
    ControllerBinding& b = plan->setup.controllers.at(e.name);
    b.make = [src = source_of(e)](const ControllerOptions& o, std::string*) {
      return python::make_law(src, o);  // a law that fails throws python::LawError
    };
  }
}

std::vector<LawCode> python_law_code(const spec::Spec& s) {
  std::vector<LawCode> code;
  for (const spec::ControllerEntry& e : s.servo().controllers) {
    if (!is_python(e)) continue;
    LawCode c{e.name, python::source_file(source_of(e)), ""};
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
