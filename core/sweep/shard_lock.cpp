#include "sweep/shard_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace fs = std::filesystem;

namespace vs {

std::string study_file_stem(const std::string& name, const Shard& shard) {
  return shard.whole() ? name : name + "@" + shard.folder();
}

std::string journal_path(const std::string& root, const std::string& name, const Shard& shard) {
  return (fs::path(root) / ("." + study_file_stem(name, shard) + ".journal")).string();
}

SweepLock::~SweepLock() {
  release(&shard_);
  release(&study_);
}

// An exclusive holder unlinks the file while it still holds it, so that no lock file outlives
// the runs; a shared holder does so only when it turns out to be the last (it takes the lock
// exclusively without waiting). A lock taken on a file already unlinked is retried (lock()).
void SweepLock::release(Held* held) {
  if (held->fd < 0) return;
  if (held->exclusive || ::flock(held->fd, LOCK_EX | LOCK_NB) == 0) ::unlink(held->path.c_str());
  ::close(held->fd);
  held->fd = -1;
}

SweepLock::Result SweepLock::lock(const std::string& path, bool exclusive, const std::string& what,
                                  Held* held, std::string* error) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK, 0644);
    if (fd < 0) {
      const int e = errno;
      *error = "cannot open the lock " + path + ": " +
               (e == ELOOP ? std::string("it is a symbolic link (remove it)") : std::strerror(e));
      return e == ELOOP || e == EISDIR ? Result::kRefused : Result::kFailed;
    }
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd);
      *error = "the lock " + path + " is not a regular file (remove it)";
      return Result::kRefused;
    }
    if (::flock(fd, (exclusive ? LOCK_EX : LOCK_SH) | LOCK_NB) != 0) {
      const int e = errno;
      char buf[32] = {0};
      const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
      const long pid = n > 0 ? std::atol(buf) : 0;
      ::close(fd);
      if (e != EWOULDBLOCK) {
        *error = "cannot take the lock " + path + ": " + std::strerror(e);
        return Result::kFailed;
      }
      // Shared holders leave the file empty: then the holders are shards of the study.
      *error = what + " is in use by " +
               (pid > 0 ? "another vsrun (PID " + std::to_string(pid) + ")"
                        : std::string("a run of its shards")) +
               ": wait for it to finish, or stop it (lock " + path + ")";
      return Result::kBusy;
    }
    struct stat now {};
    if (::stat(path.c_str(), &now) != 0 || now.st_ino != st.st_ino || now.st_dev != st.st_dev) {
      ::close(fd);  // unlinked by its last holder meanwhile: lock the file now at the path
      continue;
    }
    // The exclusive holder's PID, for the message of a run it excludes; no PID while shared.
    const std::string pid = exclusive ? std::to_string(::getpid()) + "\n" : std::string();
    if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
      // The lock holds without the PID in it; only the message of a second run is poorer.
    }
    *held = Held{fd, path, exclusive};
    return Result::kHeld;
  }
  *error = "cannot take the lock " + path + " (it keeps being replaced)";
  return Result::kFailed;
}

SweepLock::Result SweepLock::acquire(const std::string& root, const std::string& name,
                                     const Shard& shard, std::string* error) {
  std::error_code ec;
  fs::create_directories(root, ec);
  if (ec) {
    *error = "cannot create " + root + ": " + ec.message();
    // A file where the root or a folder above it goes is the user's to move (exit 2); the
    // system refusing (permissions, a read-only file system) is a failed run (exit 1).
    const bool file_in_the_way = ec == std::errc::not_a_directory || ec == std::errc::file_exists;
    return file_in_the_way ? Result::kRefused : Result::kFailed;
  }
  const std::string study = (fs::path(root) / name).string();
  const Result r = lock((fs::path(root) / ("." + name + ".lock")).string(), shard.whole(), study,
                        &study_, error);
  if (r != Result::kHeld || shard.whole()) return r;
  const Result s = lock((fs::path(root) / ("." + study_file_stem(name, shard) + ".lock")).string(),
                        true, study + " shard " + shard.folder(), &shard_, error);
  if (s != Result::kHeld) release(&study_);
  return s;
}

}  // namespace vs
