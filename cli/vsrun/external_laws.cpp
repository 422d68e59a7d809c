#include "external_laws.h"

#include <dlfcn.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "control/plugin.h"
#include "results/results_dir.h"

namespace fs = std::filesystem;

namespace vs::cli {
namespace {

std::mutex g_mutex;
// (spec name, entry name) -> the loaded plugin. Libraries are never unloaded: controllers
// built from them live until the sweep ends, and the process ends soon after.
std::map<std::pair<std::string, std::string>, const vsbench_plugin*> g_plugins;
// (spec name, entry name) -> the library's code: its path and sha256, taken when it was loaded.
std::map<std::pair<std::string, std::string>, LawCode> g_code;

std::string where(const spec::ControllerEntry& e, std::size_t i, const char* key) {
  std::string s = e.source_file;
  if (e.source_line > 0)
    s += ":" + std::to_string(e.source_line) + ":" + std::to_string(e.source_column);
  return s + ": controllers[" + std::to_string(i) + "]." + key + ": ";
}

std::unique_ptr<Controller> create(const vsbench_plugin* p, const ControllerOptions& o,
                                   std::string* why) {
  char buf[512] = "";
  std::unique_ptr<Controller> c(p->create(&o, buf, sizeof buf));
  if (!c && why) *why = buf[0] ? buf : "the plugin built no controller (no reason given)";
  return c;
}

// The plugin of one entry, or nullptr with the reason.
const vsbench_plugin* load_plugin(const std::string& path, std::string* why) {
  void* lib = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!lib) {
    const char* err = dlerror();
    *why = "cannot load '" + path + "' as a plugin: " + (err ? err : "unknown error");
    return nullptr;
  }
  auto entry = reinterpret_cast<vsbench_plugin_entry_fn>(dlsym(lib, VSBENCH_PLUGIN_ENTRY_NAME));
  if (!entry) {
    dlclose(lib);
    *why = "'" + path + "' is not a vsbench plugin (it exports no " VSBENCH_PLUGIN_ENTRY_NAME
           "; see docs/EXTENDING.md)";
    return nullptr;
  }
  const vsbench_plugin* p = entry();
  if (!p || p->abi_version != VSBENCH_PLUGIN_ABI_VERSION) {
    *why = "'" + path + "' was built for plugin ABI " +
           (p ? std::to_string(p->abi_version) : std::string("(none)")) + ", this vsrun has " +
           std::to_string(VSBENCH_PLUGIN_ABI_VERSION) +
           ": rebuild it against this vsbench's installed package";
    return nullptr;  // kept loaded: its static data may still be referenced by nothing, harmless
  }
  if (p->layout != plugin_layout() || !p->create) {
    *why = "'" + path + "' was built with other vsbench headers or compiler flags (type layout " +
           std::to_string(p->layout) + ", this vsrun has " + std::to_string(plugin_layout()) +
           "): rebuild it against this vsbench's installed package";
    return nullptr;
  }
  return p;
}

}  // namespace

bool load_external_laws(const spec::Spec& s, const std::string& spec_path,
                        std::vector<std::string>* errors) {
  if (!s.is_servo()) return true;  // the homography study runs no laws
  const std::size_t before = errors->size();
  const fs::path dir = fs::absolute(fs::path(spec_path)).parent_path();
  const SweepSetup setup = make_setup(s);  // the options each entry's controller gets
  for (std::size_t i = 0; i < s.servo().controllers.size(); ++i) {
    const spec::ControllerEntry& e = s.servo().controllers[i];
    if (e.kind != spec::ControllerEntry::Kind::kPlugin) continue;
    const fs::path written(e.plugin);
    const std::string path = (written.is_absolute() ? written : dir / written).lexically_normal();
    std::string why;
    const vsbench_plugin* p = load_plugin(path, &why);
    if (!p) {
      errors->push_back(where(e, i, "plugin") + why);
      continue;
    }
    if (!create(p, setup.controllers.at(e.name).options, &why)) {
      errors->push_back(where(e, i, "options") + "the plugin '" + std::string(p->law) +
                        "' refuses its options: " + why);
      continue;
    }
    std::ifstream f(path, std::ios::binary);
    std::ostringstream bytes;
    bytes << f.rdbuf();
    std::lock_guard<std::mutex> lock(g_mutex);
    g_plugins[{s.name, e.name}] = p;
    g_code[{s.name, e.name}] = LawCode{e.name, path, sha256_hex(bytes.str())};
  }
  return errors->size() == before;
}

void bind_external_laws(const spec::Spec& s, SweepPlan* plan) {
  for (const spec::ControllerEntry& e : s.servo().controllers) {
    if (e.kind != spec::ControllerEntry::Kind::kPlugin) continue;
    const vsbench_plugin* p = nullptr;
    {
      std::lock_guard<std::mutex> lock(g_mutex);
      const auto it = g_plugins.find({s.name, e.name});
      if (it == g_plugins.end())
        throw std::logic_error("plugin of controller '" + e.name + "' not loaded");
      p = it->second;
    }
    plan->setup.controllers.at(e.name).make = [p](const ControllerOptions& o, std::string* why) {
      return create(p, o, why);
    };
  }
}

std::vector<LawCode> plugin_law_code(const spec::Spec& s) {
  std::vector<LawCode> code;
  std::lock_guard<std::mutex> lock(g_mutex);
  for (const spec::ControllerEntry& e : s.servo().controllers)
    if (e.kind == spec::ControllerEntry::Kind::kPlugin) code.push_back(g_code.at({s.name, e.name}));
  return code;
}

}  // namespace vs::cli
