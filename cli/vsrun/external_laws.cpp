#include "external_laws.h"

#include <dlfcn.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "control/plugin.h"
#include "python_laws.h"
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

// The file of code an entry of a spec runs, named before it is loaded.
struct CodeFile {
  std::size_t index = 0;    // controllers[index]
  const char* key = "";     // "plugin" or "python"
  std::string path;         // resolved; "" when a Python module is not found (its import says why)
  std::string sha256;       // of the bytes read, "" if they could not be read
  std::string problem;      // why the file cannot be loaded, "" if it can
  int fd = -1;              // a plugin's library, open: loaded from the bytes hashed
};

// Opens `path` if it is a regular file (O_NONBLOCK: a FIFO or a device never blocks the
// open, and is refused) and hashes its bytes. The descriptor, or -1 with `why` (the reason
// alone: "No such file or directory", "not a regular file ...").
int open_and_hash(const std::string& path, std::string* sha256, std::string* why) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    *why = std::strerror(errno);
    return -1;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    *why = "not a regular file (a folder, FIFO or device cannot hold a law)";
    return -1;
  }
  std::string bytes;
  char buf[1 << 16];
  for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      *why = std::strerror(errno);
      ::close(fd);
      return -1;
    }
    bytes.append(buf, static_cast<std::size_t>(n));
  }
  *sha256 = sha256_hex(bytes);
  return fd;
}

// The code files of `s`'s plugin and python entries, found and hashed, nothing loaded.
std::vector<CodeFile> code_files(const spec::Spec& s, const std::string& spec_path) {
  std::vector<CodeFile> files;
  const fs::path dir = fs::absolute(fs::path(spec_path)).parent_path();
  for (std::size_t i = 0; i < s.servo().controllers.size(); ++i) {
    const spec::ControllerEntry& e = s.servo().controllers[i];
    CodeFile f;
    f.index = i;
    if (e.kind == spec::ControllerEntry::Kind::kPlugin) {
      const fs::path written(e.plugin);
      f.key = "plugin";
      f.path = (written.is_absolute() ? written : dir / written).lexically_normal().string();
    } else if (e.kind == spec::ControllerEntry::Kind::kPython) {
      f.key = "python";
      f.path = python::locate_law(python_source(e, spec_path));
    } else {
      continue;
    }
    std::string why;
    if (f.key == std::string("plugin")) {
      f.fd = open_and_hash(f.path, &f.sha256, &why);
      if (f.fd < 0) f.problem = "cannot load '" + f.path + "' as a plugin: " + why;
    } else if (!f.path.empty() && fs::exists(f.path)) {  // a missing file: its import says so
      const int fd = open_and_hash(f.path, &f.sha256, &why);
      if (fd < 0) f.problem = "cannot import '" + f.path + "': " + why;
      else ::close(fd);  // Python reads the file itself
    }
    files.push_back(std::move(f));
  }
  return files;
}

// The lines that name what `files` will run, for stderr.
std::string describe(const spec::Spec& s, const std::string& spec_path,
                     const std::vector<CodeFile>& files) {
  std::string text = "vsrun: " + spec_path + " runs code from outside vsbench, loaded next "
                     "(--no-external refuses it; docs/SPEC.md, Limits):\n";
  for (const CodeFile& f : files) {
    const spec::ControllerEntry& e = s.servo().controllers[f.index];
    text += "  controllers[" + std::to_string(f.index) + "] '" + e.name + "': " + f.key + " ";
    if (f.key == std::string("python")) text += e.python + " -> ";
    text += f.path.empty() ? std::string("(module not found)") : f.path;
    text += f.sha256.empty() ? "" : " sha256 " + f.sha256;
    text += "\n";
  }
  return text;
}

// The plugin in the library open at `fd` (read from `path`), or nullptr with the reason.
const vsbench_plugin* load_plugin(const std::string& path, int fd, std::string* why) {
  // Loaded through the descriptor, so that the bytes loaded are the bytes hashed and named.
  const std::string by_fd = "/proc/self/fd/" + std::to_string(fd);
  void* lib = dlopen(by_fd.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!lib) {
    const char* err = dlerror();
    std::string text = err ? err : "unknown error";
    for (std::size_t at; (at = text.find(by_fd)) != std::string::npos;) text.replace(at, by_fd.size(), path);
    *why = "cannot load '" + path + "' as a plugin: " + text;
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

// Loads the plugin of each `plugin:` file and builds one controller with the entry's options,
// so that a library that is not a plugin, a plugin built for another ABI, or options the law
// refuses are errors before anything runs. The loaded laws are kept for bind_external_laws
// until the process exits. Closes the files' descriptors.
void load_plugins(const spec::Spec& s, const SweepSetup& setup, std::vector<CodeFile>* files,
                  std::vector<std::string>* errors) {
  for (CodeFile& f : *files) {
    if (f.fd < 0) continue;
    const spec::ControllerEntry& e = s.servo().controllers[f.index];
    std::string why;
    const vsbench_plugin* p = load_plugin(f.path, f.fd, &why);
    ::close(f.fd);
    f.fd = -1;
    if (!p) {
      errors->push_back(where(e, f.index, "plugin") + why);
      continue;
    }
    if (!create(p, setup.controllers.at(e.name).options, &why)) {
      errors->push_back(where(e, f.index, "options") + "the plugin '" + std::string(p->law) +
                        "' refuses its options: " + why);
      continue;
    }
    std::lock_guard<std::mutex> lock(g_mutex);
    g_plugins[{s.name, e.name}] = p;
    g_code[{s.name, e.name}] = LawCode{e.name, f.path, f.sha256};
  }
}

}  // namespace

bool check_external_laws(const spec::Spec& s, const std::string& spec_path, bool no_external,
                         std::vector<std::string>* errors) {
  if (!s.is_servo()) return true;  // the homography study runs no laws
  const std::size_t before = errors->size();
  if (no_external) {
    for (std::size_t i = 0; i < s.servo().controllers.size(); ++i) {
      const spec::ControllerEntry& e = s.servo().controllers[i];
      const bool plugin = e.kind == spec::ControllerEntry::Kind::kPlugin;
      if (plugin || e.kind == spec::ControllerEntry::Kind::kPython)
        errors->push_back(where(e, i, plugin ? "plugin" : "python") + "'" +
                          (plugin ? e.plugin : e.python) + "' is code from outside vsbench, "
                          "refused by --no-external (expected only the built-in laws)");
    }
    return errors->size() == before;
  }
  std::vector<CodeFile> files = code_files(s, spec_path);
  if (files.empty()) return true;
  std::cerr << describe(s, spec_path, files) << std::flush;
  for (CodeFile& f : files)
    if (!f.problem.empty()) errors->push_back(where(s.servo().controllers[f.index], f.index, f.key) + f.problem);
  if (errors->size() != before) {
    for (CodeFile& f : files)
      if (f.fd >= 0) ::close(f.fd);
    return false;
  }
  const SweepSetup setup = make_setup(s);  // the options each entry's controller gets
  load_plugins(s, setup, &files, errors);
  if (errors->size() != before) return false;
  const bool python = std::any_of(files.begin(), files.end(), [](const CodeFile& f) {
    return f.key == std::string("python");
  });
  if (!python) return true;
  // The goal every episode gives its law (the first sigma's sensor sees it noise-free).
  const Goal goal = episode_goal(setup.episode, *setup.make_sensor(s.noise.sigma_px.values.at(0)));
  for (std::string& e : check_python_laws(s, spec_path, setup, goal)) errors->push_back(std::move(e));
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
