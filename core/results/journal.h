// The sweep journal: every finished episode is appended as one line to a file beside the
// results folder, so an interrupted sweep (SIGINT, SIGTERM, SIGKILL, power loss) can be resumed
// with `vsrun --resume` and finish with the same results as a run that never stopped.
//
// Format: a header line "vsbench-journal 3 <spec sha256> <episodes> <metric>,<metric>,...",
// naming every metric of episode/metrics.csv in table order, then one line per episode:
// "<id> <outcome> <metric>..." with those metrics, as hex floats (exact, the counts too). A
// journal whose header names other metrics (a vsrun with a metric added or removed) is refused
// by load(), as is one of another spec. Lines are written in batches of whole lines (up to
// kBatchBytes, or kBatchAge old) with one write(2) each on an O_APPEND descriptor: a crash
// takes back at most the last batch, whose episodes a resume runs again, and leaves at most
// one torn last line, which load() ignores. A batch, not one write(2) per episode: the sweep's
// threads took turns in a lock for a system call every 20-50 us of IBVS. The journal's own
// thread writes what waits every kSyncInterval and fdatasyncs the file (the header at once),
// so that the sweep's threads never wait for the disk.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "episode/episode.h"
#include "results/file_io.h"  // read_regular_file, for the readers of a journal and its folder

namespace vs {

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

  // Writes what waits, syncs it (unless syncing was stopped) and closes.
  ~Journal();
  void append(std::int64_t id, const EpisodeResult& r);  // thread-safe
  void sync();  // written and on the disk now
  // No fdatasync any more, from the thread or the destructor: the sweep is over and its results
  // are written next (a power loss then may take back the last interval's lines, whose
  // episodes a resume runs again). On ext4 a journal synced while the results are written
  // waits for their data too (ordered mode commits it first): 10-100 ms on a virtual disk.
  void stop_syncing();

  static constexpr std::size_t kBatchBytes = 64 << 10;
  static constexpr std::chrono::milliseconds kBatchAge{50};
  // How much a power loss may take back.
  static constexpr std::chrono::milliseconds kSyncInterval{200};

 private:
  explicit Journal(int fd);
  void sync_every_interval();
  void flush();                               // writes what waits
  void write_batch(const std::string& lines);

  const int fd_;
  std::mutex mu_;  // guards pending_, pending_since_, stopping_, sync_stopped_
  std::string pending_;
  std::chrono::steady_clock::time_point pending_since_;
  bool stopping_ = false;
  bool sync_stopped_ = false;
  std::mutex write_mu_;  // one write(2) at a time; guards failed_
  bool failed_ = false;  // a write failed: nothing more is written (see write_batch)
  std::condition_variable wake_;
  std::thread syncer_;
};

// Appends " <v>" as the journal writes a metric: a hexadecimal float ("0x1.8p+1", "-0x0p+0",
// "inf", "nan"), which strtod reads back exactly.
void append_hex_float(std::string* line, double v);

}  // namespace vs
