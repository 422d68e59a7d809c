#include "results/journal.h"

#include "results/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cmath>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

namespace vs {

namespace {
// The layout of the header and record lines. Which metrics a record holds is not part of it:
// the header names them (journal_metrics), so a journal written with other metrics is refused
// by name at load, not read as records that all fail to parse.
constexpr int kJournalVersion = 3;

// The metrics of a record, in order, as the header names them: "iterations,final_error_px,...".
std::string journal_metrics() {
  std::string names;
  for (const MetricInfo& m : metric_table()) names += (names.empty() ? "" : ",") + std::string(m.name);
  return names;
}

// Empty when the header names this vsrun's metrics in its order; else what differs, in words.
std::string metrics_differ(const std::string& journal_names) {
  if (journal_names == journal_metrics()) return "";
  std::vector<std::string> theirs, ours;
  std::stringstream ss(journal_names);
  for (std::string name; std::getline(ss, name, ',');) theirs.push_back(name);
  for (const MetricInfo& m : metric_table()) ours.push_back(m.name);
  // The names of `a` that `b` lacks, comma-separated.
  auto missing = [](const std::vector<std::string>& a, const std::vector<std::string>& b) {
    std::string names;
    for (const std::string& n : a)
      if (std::find(b.begin(), b.end(), n) == b.end()) names += (names.empty() ? "" : ", ") + n;
    return names;
  };
  const std::string lacks = missing(ours, theirs), extra = missing(theirs, ours);
  std::string what;
  if (!lacks.empty()) what = "lacks the metrics " + lacks;
  if (!extra.empty())
    what += (what.empty() ? "" : " and ") + ("records metrics this vsrun does not (" + extra + ")");
  return what.empty() ? "records this vsrun's metrics in another order" : what;
}

// One record line: id, outcome, every metric; anything else (a torn or foreign line) is false.
bool parse_record(const std::string& line, long long* id, EpisodeResult* r) {
  const char* p = line.c_str();
  char* end = nullptr;
  errno = 0;
  *id = std::strtoll(p, &end, 10);
  if (end == p || errno != 0 || *end != ' ') return false;
  p = end;
  const long outcome = std::strtol(p, &end, 10);
  if (end == p || outcome < 0 || outcome >= kNumOutcomes) return false;
  r->outcome = static_cast<Outcome>(outcome);
  p = end;
  for (const MetricInfo& m : metric_table()) {
    if (*p != ' ') return false;
    const double v = std::strtod(p, &end);
    if (end == p) return false;
    // A count is a whole number its type holds (a foreign line could hold 1e43 there).
    if (m.type != MetricType::kReal &&
        !(v == std::trunc(v) && (m.type == MetricType::kInt
                                     ? v >= INT32_MIN && v <= INT32_MAX
                                     : v >= -0x1p63 && v < 0x1p63)))
      return false;
    set_metric_value(r, m.id, v);
    p = end;
  }
  return *p == '\0';
}

}  // namespace

void append_hex_float(std::string* line, double v) {
  // std::to_chars in hex is printf's %a without the "0x" (and without its locale and format
  // parsing, which cost more than the rest of an episode's bookkeeping).
  char buf[40];
  char* p = buf;
  *p++ = ' ';
  if (std::isfinite(v)) {
    if (std::signbit(v)) *p++ = '-';
    *p++ = '0';
    *p++ = 'x';
    p = std::to_chars(p, buf + sizeof buf, std::fabs(v), std::chars_format::hex).ptr;
  } else {
    p = std::to_chars(p, buf + sizeof buf, v).ptr;  // inf, -inf, nan, -nan
  }
  line->append(buf, p);
}

std::unique_ptr<Journal> Journal::create(const std::string& path, const std::string& sha256,
                                         std::int64_t episodes, std::string* error) {
  // Never through a link (a planted `.<name>.journal -> ~/thesis.tex` must not be truncated):
  // an old journal file is unlinked and a new one created exclusively, so that a link planted
  // in between makes the open fail instead of being followed. Devices (/dev/null) are opened
  // as they are.
  struct stat st {};
  int flags = O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | O_NOFOLLOW | O_EXCL;
  if (::lstat(path.c_str(), &st) == 0) {
    if (S_ISLNK(st.st_mode) || S_ISDIR(st.st_mode)) {
      *error = "cannot create the journal " + path + ": it is a " +
               (S_ISLNK(st.st_mode) ? "symbolic link" : "folder") +
               " (vsrun does not write through links; remove it)";
      return nullptr;
    }
    if (S_ISREG(st.st_mode)) {
      if (::unlink(path.c_str()) != 0 && errno != ENOENT) {
        *error = "cannot replace the journal " + path + ": " + std::strerror(errno);
        return nullptr;
      }
    } else {
      flags = (flags & ~(O_EXCL | O_CREAT)) | O_NONBLOCK;
    }
  }
  const int fd = ::open(path.c_str(), flags, 0644);
  if (fd < 0) {
    *error = "cannot create the journal " + path + ": " + std::strerror(errno);
    return nullptr;
  }
  if (!write_all(fd, "vsbench-journal " + std::to_string(kJournalVersion) + " " + sha256 + " " +
                        std::to_string(episodes) + " " + journal_metrics() + "\n")) {
    *error = "cannot write the journal " + path + ": " + std::strerror(errno);
    ::close(fd);
    return nullptr;
  }
  return std::unique_ptr<Journal>(new Journal(fd));  // whose thread syncs the header first
}

std::unique_ptr<Journal> Journal::append_to(const std::string& path, std::string* error) {
  const int fd = ::open(path.c_str(), O_RDWR | O_APPEND | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) {
    *error = "cannot open the journal " + path + ": " + std::strerror(errno);
    return nullptr;
  }
  // A crash or a full disk may have torn the last line: cut it off, so that new lines do not
  // continue it (a torn line followed by a whole one could read as one valid, wrong line).
  const off_t end = ::lseek(fd, 0, SEEK_END);
  off_t keep = end;
  char c = 0;
  while (keep > 0 && ::pread(fd, &c, 1, keep - 1) == 1 && c != '\n') --keep;
  if (keep != end && ::ftruncate(fd, keep) != 0) {
    *error = "cannot repair the journal " + path + ": " + std::strerror(errno);
    ::close(fd);
    return nullptr;
  }
  return std::unique_ptr<Journal>(new Journal(fd));
}

Journal::Journal(int fd) : fd_(fd), syncer_([this] { sync_every_interval(); }) {}

Journal::~Journal() {
  bool sync_now = true;
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopping_ = true;
    sync_now = !sync_stopped_;
  }
  wake_.notify_one();
  syncer_.join();
  flush();
  if (sync_now) ::fdatasync(fd_);
  ::close(fd_);
}

void Journal::stop_syncing() {
  std::lock_guard<std::mutex> lock(mu_);
  sync_stopped_ = true;
}

// fdatasync waits for the disk (milliseconds on a virtual disk): done here, outside the lock,
// a worker thread that finishes an episode meanwhile goes on without waiting.
void Journal::sync_every_interval() {
  std::unique_lock<std::mutex> lock(mu_);
  for (bool first = true;; first = false) {
    if (!first && wake_.wait_for(lock, kSyncInterval, [this] { return stopping_; })) return;
    const bool sync_now = !sync_stopped_;
    lock.unlock();
    flush();
    if (sync_now) ::fdatasync(fd_);
    lock.lock();
  }
}

void Journal::append(std::int64_t id, const EpisodeResult& r) {
  std::string line;
  line.reserve(32 * (2 + metric_table().size()));
  line += std::to_string(id);
  line += ' ';
  line += std::to_string(static_cast<int>(r.outcome));
  for (const MetricInfo& m : metric_table()) append_hex_float(&line, metric_value(r, m.id));
  line += '\n';
  std::string batch;
  {
    std::lock_guard<std::mutex> lock(mu_);
    const auto now = std::chrono::steady_clock::now();
    if (pending_.empty()) {
      pending_.reserve(kBatchBytes + line.size());
      pending_since_ = now;
    }
    pending_ += line;
    if (pending_.size() >= kBatchBytes || now - pending_since_ >= kBatchAge) batch.swap(pending_);
  }
  if (!batch.empty()) write_batch(batch);
}

void Journal::flush() {
  std::string batch;
  {
    std::lock_guard<std::mutex> lock(mu_);
    batch.swap(pending_);
  }
  if (!batch.empty()) write_batch(batch);
}

void Journal::write_batch(const std::string& lines) {
  std::lock_guard<std::mutex> lock(write_mu_);
  if (failed_) return;
  // Disk full or I/O error: stop journaling, so that a torn line can only be the last one
  // (which load() ignores). The episodes not journaled are rerun by --resume.
  if (!write_all(fd_, lines)) failed_ = true;
}

void Journal::sync() {
  flush();
  ::fdatasync(fd_);
}

bool Journal::load(const std::string& path, const std::string& sha256, std::int64_t episodes,
                   std::map<std::int64_t, EpisodeResult>* done, std::string* error) {
  std::string text;
  if (!read_regular_file(path, &text, error)) return false;
  std::istringstream f(text);
  std::string header;
  std::getline(f, header);
  std::istringstream hs(header);
  std::string magic, sha, metrics;
  int version = 0;
  long long n = -1;
  hs >> magic >> version >> sha >> n >> metrics;
  if (magic != "vsbench-journal") {
    *error = path + " is not a vsbench journal";
    return false;
  }
  if (version != kJournalVersion) {
    *error = "the journal " + path + " has format " + std::to_string(version) + ", this vsrun " +
             "writes " + std::to_string(kJournalVersion) +
             ": rerun without --resume (and with --force) to start over";
    return false;
  }
  if (const std::string differ = metrics_differ(metrics); !differ.empty()) {
    *error = "the journal " + path + " " + differ + " (it was written by a vsrun recording " +
             (metrics.empty() ? std::string("no metrics") : metrics) + "; this one records " +
             journal_metrics() + "): rerun without --resume (and with --force) to start over";
    return false;
  }
  if (sha != sha256 || n != episodes) {
    *error = "the spec changed since the interrupted run (journal " + path + " is for spec sha256 " +
             sha.substr(0, 12) + "..., this spec is " + sha256.substr(0, 12) +
             "...): rerun without --resume (and with --force) to start over";
    return false;
  }
  std::string line;
  while (std::getline(f, line)) {
    if (f.eof()) break;  // a last line without '\n' was torn by a crash: ignore it
    EpisodeResult r;
    long long id;
    if (!parse_record(line, &id, &r) || id < 0 || id >= episodes) continue;
    (*done)[id] = r;
  }
  return true;
}

}  // namespace vs
