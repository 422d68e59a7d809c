// The sweep journal: every finished episode is appended as one line to a file beside the
// results folder, so an interrupted sweep (SIGINT, SIGTERM, SIGKILL, power loss) can be resumed
// with `vsrun --resume` and finish with the same results as a run that never stopped.
//
// Format: a header line "vsbench-journal 3 <spec sha256> <episodes> <metric>,<metric>,...",
// naming every metric of episode/metrics.csv in table order, then one line per episode:
// "<id> <outcome> <metric>..." with those metrics, as hex floats (exact, the counts too). A
// journal whose header names other metrics (a vsrun with a metric added or removed) is refused
// by load(), as is one of another spec. Lines are
// written with one write(2) each on an O_APPEND descriptor (a crash leaves at most one torn
// last line, which load() ignores) and fdatasync'ed at most every `sync_interval_s` seconds.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "episode/episode.h"

namespace vs {

// Reads a whole regular file without following a symbolic link; false with the reason.
bool read_regular_file(const std::string& path, std::string* out, std::string* error);

class Journal {
 public:
  // Starts a new journal at `path`, replacing an old journal file (never following a link).
  static std::unique_ptr<Journal> create(const std::string& path, const std::string& sha256,
                                         std::int64_t episodes, std::string* error);
  // Re-opens an existing journal for appending after load().
  static std::unique_ptr<Journal> append_to(const std::string& path, std::string* error);
  // Reads the episodes a journal holds. False with a message if the file is not a journal of
  // this spec (sha256 or episode count differ).
  static bool load(const std::string& path, const std::string& sha256, std::int64_t episodes,
                   std::map<std::int64_t, EpisodeResult>* done, std::string* error);

  ~Journal();
  void append(std::int64_t id, const EpisodeResult& r);  // thread-safe
  void sync();

  double sync_interval_s = 0.2;

 private:
  explicit Journal(int fd) : fd_(fd) {}
  int fd_;
  std::mutex mu_;
  double last_sync_ = 0;
};

}  // namespace vs
