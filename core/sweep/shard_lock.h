// One exclusion per study, shards included, and the names of a study's files beside its results
// folder in the results root (its journal and locks).
//
// A whole run and a merge of study <name> hold `.<name>.lock` exclusively; a shard holds it
// shared, so the shards of one study run side by side (a Slurm array starts them at once) while
// a whole run or a merge excludes every one of them, and holds its own `.<name>@K-of-N.lock`
// exclusively, so a second run of the same shard is refused. The locks are flock(2) locks,
// released by the kernel when their holder dies (SIGKILL included).
//
// Names cannot collide: a study's name has only `A-Z a-z 0-9 _ . -` (spec/spec_yaml.cpp), so
// the '@' of a shard's files is in no study's (study `a.3-of-8` has `.a.3-of-8.journal`, shard
// 3/8 of study `a` has `.a@3-of-8.journal`).
#pragma once

#include <string>

#include "sweep/shard.h"

namespace vs {

// `<name>` for the whole study, `<name>@K-of-N` for a shard: the stem of its journal and lock.
std::string study_file_stem(const std::string& name, const Shard& shard);
// `<root>/.<stem>.journal`
std::string journal_path(const std::string& root, const std::string& name, const Shard& shard);

class SweepLock {
 public:
  enum class Result {
    kHeld,     // the run holds its locks
    kBusy,     // another vsrun holds one (a usage error: exit 2)
    kRefused,  // a lock path is a link or not a regular file, or a file is where the root
               // goes (the user's to fix: exit 2)
    kFailed,   // the system refused (permission, read-only file system: the run failed, exit 1)
  };

  SweepLock() = default;
  ~SweepLock();
  SweepLock(const SweepLock&) = delete;
  SweepLock& operator=(const SweepLock&) = delete;

  // The locks of `shard` of study `name` in the results root `root` (created if missing):
  // the study's lock exclusively for the whole study (shard.whole(): a run or a merge), shared
  // and the shard's own exclusively for a shard. Never blocks. Anything but kHeld comes with a
  // message in *error (the holder's PID when an exclusive holder is known).
  Result acquire(const std::string& root, const std::string& name, const Shard& shard,
                 std::string* error);

 private:
  struct Held {
    int fd = -1;
    std::string path;
    bool exclusive = false;
  };
  Result lock(const std::string& path, bool exclusive, const std::string& what, Held* held,
              std::string* error);
  static void release(Held* held);

  Held study_, shard_;
};

}  // namespace vs
