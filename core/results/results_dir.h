// A results folder, written whole or not at all: files go into a hidden temporary folder next
// to the destination, which is renamed into place by commit(). Destroying an uncommitted
// ResultsDir removes the temporary folder, so an interrupted run leaves nothing half-written.
//
// Nothing here follows a symbolic link it did not make: a destination, journal, lock or staged
// file that is a link is an error, never a target to write through.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace vs {

class ResultsDir {
 public:
  // root: e.g. "results"; name: the spec name. Fails (ok() == false, error()) if the
  // destination exists and !force, is a symbolic link, or the temporary folder cannot be
  // created.
  ResultsDir(const std::string& root, const std::string& name, bool force);
  ~ResultsDir();
  ResultsDir(const ResultsDir&) = delete;
  ResultsDir& operator=(const ResultsDir&) = delete;

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  const std::string& staging() const { return staging_; }   // write files here
  const std::string& destination() const { return dest_; }

  // Writes `content` to staging/relpath (creating subfolders); false + error() on failure.
  bool write(const std::string& relpath, const std::string& content);
  // The sha256 of every file written so far, by relpath (what the manifest records).
  const std::map<std::string, std::string>& written() const { return written_; }
  // Moves the staging folder into place (replacing an existing one when forced).
  bool commit();

 private:
  std::string dest_, staging_, error_;
  std::map<std::string, std::string> written_;
  bool force_ = false, committed_ = false;
};

// Creates `path` exclusively (O_EXCL, never through a link) and writes `content`; false with
// the reason (strerror) otherwise.
bool write_new_file(const std::string& path, const std::string& content, std::string* error);

// "" if `dest` is absent, or present and a real folder; else why it cannot be a results folder
// (a symbolic link, dangling or not, or a file).
std::string destination_problem(const std::string& dest);

// Puts the finished folder `staging` at `dest` in one atomic step. An existing `dest` is
// replaced only if `replace`: by an exchange (renameat2 RENAME_EXCHANGE), after which the old
// folder, now at `staging`, is removed. Without RENAME_EXCHANGE (some file systems) the old
// folder is moved to `staging + ".old"` first; remove_stale_staging() restores it if a crash
// left it as the only copy. False with a message, `dest` as it was.
bool commit_folder(const std::string& staging, const std::string& dest, bool replace,
                   std::string* error);

// Removes the folders `<root>/<prefix><pid>` whose process no longer exists: the staging
// folders of runs killed by SIGKILL or power loss. A `<prefix><pid>.old` folder (an old copy
// moved aside by commit_folder) is moved back to `dest` when `dest` is missing, never deleted
// as the only copy. Links and files with these names are left alone.
void remove_stale_staging(const std::string& root, const std::string& prefix,
                          const std::string& dest);

// An exclusive lock on one study (`<root>/.<name>.lock`, flock(2)), held from the first check
// to the commit, so that a second vsrun on the same study fails at once instead of mixing its
// journal or results with this one's. The lock file holds the PID of its holder.
class StudyLock {
 public:
  StudyLock() = default;
  ~StudyLock();
  StudyLock(const StudyLock&) = delete;
  StudyLock& operator=(const StudyLock&) = delete;
  // False with a message naming the holder's PID if another process holds it.
  bool acquire(const std::string& root, const std::string& name, std::string* error);

 private:
  int fd_ = -1;
  std::string path_;
};

// Hex sha256 of a string.
std::string sha256_hex(const std::string& data);

}  // namespace vs
