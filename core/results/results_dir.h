// A results folder, written whole or not at all: files go into a hidden temporary folder next
// to the destination, which is renamed into place by commit(). Destroying an uncommitted
// ResultsDir removes the temporary folder, so an interrupted run leaves nothing half-written.
//
// Nothing here follows a symbolic link it did not make: a destination, journal, lock or staged
// file that is a link is an error, never a target to write through.
#pragma once

#include "results/file_io.h"  // sha256_hex, write_all, read_regular_file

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

// Removes the staging folder of every ResultsDir of this process that is neither committed
// nor destroyed, for an exit that cannot unwind the stack: vsrun ending a Python law that does
// not return after an interrupt (cli/python_bridge/). Not async-signal-safe.
void remove_uncommitted_staging();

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

// Puts `content` at the file `dest` in one atomic step, as commit_folder does a folder: it is
// written to a hidden file beside `dest` (O_EXCL, O_NOFOLLOW), then renamed into place. An
// existing `dest` is replaced only if `replace`; a `dest` that is a symbolic link (dangling or
// not) or a folder is refused, never written through. False with a message, `dest` as it was;
// `refused` (when given) tells a refused destination from a failed write.
bool write_file_atomically(const std::string& dest, const std::string& content, bool replace,
                           std::string* error, bool* refused = nullptr);

// `path` with its parent resolved by the kernel (realpath(3) of the part that exists: links
// and `..` as open(2) follows them) and its last component kept as given, so that
// `P/L/../name` (L a link) names the folder open(2) reaches, not P/name as a text
// normalization would. False with a message when the last component is empty, `.` or `..`.
bool resolve_parent(const std::string& path, std::string* resolved, std::string* error);

// Removes the folders `<root>/<prefix><pid>` whose process no longer exists: the staging
// folders of runs killed by SIGKILL or power loss. A `<prefix><pid>.old` folder (an old copy
// moved aside by commit_folder) is moved back to `dest` when `dest` is missing, never deleted
// as the only copy. Links and files with these names are left alone.
void remove_stale_staging(const std::string& root, const std::string& prefix,
                          const std::string& dest);

}  // namespace vs
