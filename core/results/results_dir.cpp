#include "results/results_dir.h"

#include <openssl/evp.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>

#include <filesystem>
#include <fstream>
#include <system_error>

namespace fs = std::filesystem;

namespace vs {

ResultsDir::ResultsDir(const std::string& root, const std::string& name, bool force)
    : force_(force) {
  const fs::path dest = fs::path(root) / name;
  dest_ = dest.string();
  std::error_code ec;
  if (fs::exists(dest, ec) && !force) {
    error_ = dest_ + " already exists (use --force to replace it)";
    return;
  }
  fs::create_directories(root, ec);
  if (ec) {
    error_ = "cannot create " + root + ": " + ec.message();
    return;
  }
  // Staging folders of runs that were killed (SIGKILL, power loss) are removed here.
  const std::string prefix = "." + name + ".tmp-";
  remove_stale_staging(root, prefix);
  staging_ = (fs::path(root) / (prefix + std::to_string(::getpid()))).string();
  fs::remove_all(staging_, ec);
  fs::create_directories(staging_, ec);
  if (ec) error_ = "cannot create " + staging_ + ": " + ec.message();
}

ResultsDir::~ResultsDir() {
  if (!committed_ && !staging_.empty()) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

bool ResultsDir::write(const std::string& relpath, const std::string& content) {
  if (!ok()) return false;
  const fs::path p = fs::path(staging_) / relpath;
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  std::ofstream f(p, std::ios::binary);
  f << content;
  f.flush();
  if (!f) {
    error_ = "cannot write " + p.string();
    return false;
  }
  return true;
}

bool ResultsDir::commit() {
  if (!ok()) return false;
  std::error_code ec;
  std::string old;
  if (fs::exists(dest_, ec)) {
    if (!force_) {
      error_ = dest_ + " already exists (use --force to replace it)";
      return false;
    }
    old = staging_ + ".old";
    fs::rename(dest_, old, ec);
    if (ec) {
      error_ = "cannot move the old " + dest_ + " aside: " + ec.message();
      return false;
    }
  }
  fs::rename(staging_, dest_, ec);
  if (ec) {
    error_ = "cannot rename " + staging_ + " to " + dest_ + ": " + ec.message();
    if (!old.empty()) fs::rename(old, dest_, ec);
    return false;
  }
  committed_ = true;
  if (!old.empty()) fs::remove_all(old, ec);
  return true;
}

void remove_stale_staging(const std::string& root, const std::string& prefix) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(root, ec)) {
    const std::string f = entry.path().filename().string();
    if (f.rfind(prefix, 0) != 0) continue;
    const long pid = std::atol(f.c_str() + prefix.size());
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      std::error_code ec2;
      fs::remove_all(entry.path(), ec2);
    }
  }
}

std::string sha256_hex(const std::string& data) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  EVP_Digest(data.data(), data.size(), md, &len, EVP_sha256(), nullptr);
  static const char* hex = "0123456789abcdef";
  std::string s;
  for (unsigned int i = 0; i < len; ++i) {
    s += hex[md[i] >> 4];
    s += hex[md[i] & 15];
  }
  return s;
}

}  // namespace vs
