#include "results/results_dir.h"

#include "results/file_io.h"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>  // renameat2, RENAME_EXCHANGE, RENAME_NOREPLACE (glibc >= 2.28)
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>
#include <system_error>

namespace fs = std::filesystem;

namespace vs {

namespace {

// The staging folders of this process's ResultsDirs that are neither committed nor destroyed.
std::mutex g_staging_mutex;
std::set<std::string> g_staging;

void forget_staging(const std::string& staging) {
  std::lock_guard<std::mutex> lock(g_staging_mutex);
  g_staging.erase(staging);
}

bool exists_no_follow(const std::string& p) {
  struct stat st {};
  return ::lstat(p.c_str(), &st) == 0;
}

}  // namespace

std::string destination_problem(const std::string& dest) {
  struct stat st {};
  if (::lstat(dest.c_str(), &st) != 0) return "";
  if (S_ISLNK(st.st_mode))
    return dest + " is a symbolic link (vsrun does not write through links; remove it)";
  if (!S_ISDIR(st.st_mode)) return dest + " exists and is not a folder";
  return "";
}

bool write_new_file(const std::string& path, const std::string& content, std::string* error) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) {
    *error = "cannot write " + path + ": " + std::strerror(errno);
    return false;
  }
  bool ok = write_all(fd, content);
  int e = errno;
  if (ok && ::close(fd) != 0) {
    ok = false;
    e = errno;
  } else if (!ok) {
    ::close(fd);
  }
  if (!ok) *error = "cannot write " + path + ": " + std::strerror(e);
  return ok;
}

ResultsDir::ResultsDir(const std::string& root, const std::string& name, bool force)
    : force_(force) {
  const fs::path dest = fs::path(root) / name;
  dest_ = dest.string();
  std::error_code ec;
  fs::create_directories(root, ec);
  if (ec) {
    error_ = "cannot create " + root + ": " + ec.message();
    return;
  }
  // Staging folders of runs that were killed (SIGKILL, power loss) are removed here, first:
  // an old copy a crash left as the only one is back in place before the checks below.
  const std::string prefix = "." + name + ".tmp-";
  remove_stale_staging(root, prefix, dest_);
  error_ = destination_problem(dest_);
  if (!ok()) return;
  if (exists_no_follow(dest_) && !force) {
    error_ = dest_ + " already exists (use --force to replace it)";
    return;
  }
  staging_ = (fs::path(root) / (prefix + std::to_string(::getpid()))).string();
  if (::mkdir(staging_.c_str(), 0755) != 0) {
    error_ = "cannot create " + staging_ + ": " + std::strerror(errno);
    staging_.clear();  // not ours: never removed
    return;
  }
  std::lock_guard<std::mutex> lock(g_staging_mutex);
  g_staging.insert(staging_);
}

ResultsDir::~ResultsDir() {
  if (!committed_ && !staging_.empty()) {
    forget_staging(staging_);
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

bool ResultsDir::write(const std::string& relpath, const std::string& content) {
  if (!ok()) return false;
  const fs::path p = fs::path(staging_) / relpath;
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  if (ec) {
    error_ = "cannot create " + p.parent_path().string() + ": " + ec.message();
    return false;
  }
  if (!write_new_file(p.string(), content, &error_)) return false;
  written_[relpath] = sha256_hex(content);
  return true;
}

bool ResultsDir::commit() {
  if (!ok()) return false;
  if (!force_ && exists_no_follow(dest_)) {
    error_ = dest_ + " already exists (use --force to replace it)";
    return false;
  }
  if (!commit_folder(staging_, dest_, force_, &error_)) return false;
  committed_ = true;
  forget_staging(staging_);
  return true;
}

void remove_uncommitted_staging() {
  std::lock_guard<std::mutex> lock(g_staging_mutex);
  for (const std::string& staging : g_staging) {
    std::error_code ec;
    fs::remove_all(staging, ec);
  }
  g_staging.clear();
}

bool commit_folder(const std::string& staging, const std::string& dest, bool replace,
                   std::string* error) {
  const std::string problem = destination_problem(dest);
  if (!problem.empty()) {
    *error = problem;
    return false;
  }
  std::error_code ec;
  if (!exists_no_follow(dest)) {
    // RENAME_NOREPLACE: a folder that appeared meanwhile is never replaced unasked.
    if (::renameat2(AT_FDCWD, staging.c_str(), AT_FDCWD, dest.c_str(), RENAME_NOREPLACE) == 0)
      return true;
    const int e = errno;
    if (e == EEXIST || e == ENOTEMPTY) {
      *error = dest + " appeared while this run was writing (use --force to replace it)";
      return false;
    }
    if (e != EINVAL && e != ENOSYS && e != ENOTSUP) {
      *error = "cannot rename " + staging + " to " + dest + ": " + std::strerror(e);
      return false;
    }
    if (::rename(staging.c_str(), dest.c_str()) != 0) {
      *error = "cannot rename " + staging + " to " + dest + ": " + std::strerror(errno);
      return false;
    }
    return true;
  }
  if (!replace) {
    *error = dest + " already exists (use --force to replace it)";
    return false;
  }
  // One atomic step: the staged folder and the old one change places; the old one, now at
  // `staging`, is removed. A crash in between leaves the new results in place.
  if (::renameat2(AT_FDCWD, staging.c_str(), AT_FDCWD, dest.c_str(), RENAME_EXCHANGE) == 0) {
    fs::remove_all(staging, ec);
    return true;
  }
  const int e = errno;
  if (e != EINVAL && e != ENOSYS && e != ENOTSUP) {
    *error = "cannot move " + staging + " into place: " + std::strerror(e);
    return false;
  }
  // File systems without RENAME_EXCHANGE: old aside, new in, old removed. A crash between the
  // two renames leaves the old copy at `.old`, which remove_stale_staging() moves back.
  const std::string old = staging + ".old";
  if (::rename(dest.c_str(), old.c_str()) != 0) {
    *error = "cannot move the old " + dest + " aside: " + std::strerror(errno);
    return false;
  }
  if (::rename(staging.c_str(), dest.c_str()) != 0) {
    *error = "cannot rename " + staging + " to " + dest + ": " + std::strerror(errno);
    ::rename(old.c_str(), dest.c_str());
    return false;
  }
  fs::remove_all(old, ec);
  return true;
}

bool write_file_atomically(const std::string& dest, const std::string& content, bool replace,
                           std::string* error, bool* refused) {
  struct stat st {};
  bool ignored = false;
  if (!refused) refused = &ignored;
  *refused = true;
  if (::lstat(dest.c_str(), &st) == 0) {
    if (S_ISLNK(st.st_mode)) {
      *error = dest + " is a symbolic link (vsrun does not write through links; remove it)";
      return false;
    }
    if (!S_ISREG(st.st_mode)) {
      *error = dest + " exists and is not a regular file";
      return false;
    }
    if (!replace) {
      *error = dest + " already exists (use --force to replace it)";
      return false;
    }
  }
  *refused = false;
  const fs::path d(dest);
  const std::string staged =
      (d.parent_path() / ("." + d.filename().string() + ".tmp-" + std::to_string(::getpid()))).string();
  ::unlink(staged.c_str());  // this process's own leftover, if any (never followed: unlink)
  if (!write_new_file(staged, content, error)) return false;
  // rename(2) replaces a link or file at `dest` itself, never what a link points to; without
  // `replace`, RENAME_NOREPLACE keeps a file that appeared meanwhile.
  int rc = replace ? ::rename(staged.c_str(), dest.c_str())
                   : ::renameat2(AT_FDCWD, staged.c_str(), AT_FDCWD, dest.c_str(), RENAME_NOREPLACE);
  if (rc != 0 && !replace && (errno == EINVAL || errno == ENOSYS || errno == ENOTSUP)) {
    // File systems without RENAME_NOREPLACE: link(2) fails as well on an existing `dest`.
    rc = ::link(staged.c_str(), dest.c_str());
    if (rc == 0) ::unlink(staged.c_str());
  }
  if (rc == 0) return true;
  const int e = errno;
  ::unlink(staged.c_str());
  *refused = e == EEXIST;
  *error = e == EEXIST ? dest + " appeared meanwhile (use --force to replace it)"
                       : "cannot rename " + staged + " to " + dest + ": " + std::strerror(e);
  return false;
}

bool resolve_parent(const std::string& path, std::string* resolved, std::string* error) {
  fs::path p(path);
  while (p.has_relative_path() && p.filename().empty()) p = p.parent_path();  // "a/b/" -> "a/b"
  const std::string base = p.filename().string();
  if (base.empty() || base == "." || base == "..") {
    *error = path + ": not a folder name (the last part of the path may not be empty, . or ..)";
    return false;
  }
  const fs::path parent = p.has_parent_path() ? p.parent_path() : fs::path(".");
  // The part that exists by realpath(3); a part that does not (a folder still to be made)
  // holds no link, so its `..` mean what they say.
  std::error_code ec;
  const fs::path real = fs::weakly_canonical(fs::absolute(parent, ec), ec);
  if (ec) {
    *error = "cannot resolve " + parent.string() + ": " + ec.message();
    return false;
  }
  *resolved = (real / base).string();
  return true;
}

void remove_stale_staging(const std::string& root, const std::string& prefix,
                          const std::string& dest) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(root, ec)) {
    const std::string f = entry.path().filename().string();
    if (f.rfind(prefix, 0) != 0) continue;
    std::error_code e2;
    if (entry.is_symlink(e2) || !entry.is_directory(e2)) continue;  // not a folder we made
    char* end = nullptr;
    const long pid = std::strtol(f.c_str() + prefix.size(), &end, 10);
    const std::string rest = end ? end : "";
    if (pid <= 0 || (rest != "" && rest != ".old")) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // still running
    if (rest == ".old" && !exists_no_follow(dest)) {
      // A crash between commit_folder's two renames: this is the only copy of the results.
      ::rename(entry.path().c_str(), dest.c_str());
      continue;
    }
    fs::remove_all(entry.path(), e2);
  }
}

}  // namespace vs
