// A results folder, written whole or not at all: files go into a hidden temporary folder next
// to the destination, which is renamed into place by commit(). Destroying an uncommitted
// ResultsDir removes the temporary folder, so an interrupted run leaves nothing half-written.
#pragma once

#include <string>

namespace vs {

class ResultsDir {
 public:
  // root: e.g. "results"; name: the spec name. Fails (ok() == false, error()) if the
  // destination exists and !force, or the temporary folder cannot be created.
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
  // Moves the staging folder into place (replacing an existing one when forced).
  bool commit();

 private:
  std::string dest_, staging_, error_;
  bool force_ = false, committed_ = false;
};

// Removes the folders `<root>/<prefix><pid>` whose process no longer exists: the staging
// folders of runs killed by SIGKILL or power loss.
void remove_stale_staging(const std::string& root, const std::string& prefix);

// Hex sha256 of a string.
std::string sha256_hex(const std::string& data);

}  // namespace vs
