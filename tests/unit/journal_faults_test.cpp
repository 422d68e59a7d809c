// The sweep journal under faults: a line torn by a crash or a full disk is never read
// as a record, not even when a resumed run appends after it, and a journal whose writes fail
// stops (so that a torn line can only be the last).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "results/journal.h"

namespace vs {
namespace {

namespace fs = std::filesystem;

EpisodeResult result(int iterations, double err) {
  EpisodeResult r;
  r.outcome = Outcome::kConverged;
  r.iterations = iterations;
  r.final_error_px = err;
  r.final_true_error_px = err / 2;
  r.max_feature_radius_px = 100 + err;
  r.max_camera_distance_m = 0.5;
  r.max_camera_rotation_deg = 30;
  r.wall_us = 77;
  return r;
}

std::string scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("vs_journal_" + std::to_string(::getpid()) + name);
  fs::remove(p);
  return p.string();
}

TEST(JournalFaults, TornLinesAreNeverRecords) {
  const std::string path = scratch("torn");
  std::string err;
  {
    auto j = Journal::create(path, "abc", 100, &err);
    ASSERT_TRUE(j) << err;
    j->append(10, result(4, 0.25));
    j->append(11, result(5, 0.5));
  }
  // A crash tore the next line after its first byte ("1" of "12 ...").
  { std::ofstream(path, std::ios::app) << "1"; }
  std::map<std::int64_t, EpisodeResult> done;
  ASSERT_TRUE(Journal::load(path, "abc", 100, &done, &err)) << err;
  EXPECT_EQ(done.size(), 2u);
  // The resumed run appends episode 27: without repair, "1" + "27 ..." would read as episode
  // 127 with episode 27's numbers.
  {
    auto j = Journal::append_to(path, &err);
    ASSERT_TRUE(j) << err;
    j->append(27, result(9, 2.0));
  }
  done.clear();
  ASSERT_TRUE(Journal::load(path, "abc", 100, &done, &err)) << err;
  ASSERT_EQ(done.size(), 3u);
  EXPECT_EQ(done.count(127), 0u);
  ASSERT_EQ(done.count(27), 1u);
  EXPECT_EQ(done[27].iterations, 9);
  EXPECT_EQ(done[27].final_error_px, 2.0);
  EXPECT_EQ(done[10].final_true_error_px, 0.125);  // hex floats: exact

  // A line torn in the middle followed by a whole one (no repair in between): the merged line
  // has too many fields and is skipped, not misread.
  { std::ofstream(path, std::ios::app) << "30 0 4 0x1p-2 0x1p-3\n31 0 6 0x1p-2 0x1p-3 0x1p+0 0x1p+0 0x1p+0 0x0p+0 5"
                                      << "32 0 6 0x1p-2 0x1p-3 0x1p+0 0x1p+0 0x1p+0 0x0p+0 5\n"; }
  done.clear();
  ASSERT_TRUE(Journal::load(path, "abc", 100, &done, &err)) << err;
  EXPECT_EQ(done.size(), 3u);
  EXPECT_EQ(done.count(30) + done.count(31) + done.count(32), 0u);
  fs::remove(path);
}

// A count that its type cannot hold (found by tests/fuzz's journal reader: converting 1e43 to
// the int iterations was undefined behaviour) makes the line no record; a whole one still is.
TEST(JournalFaults, ACountOutOfItsTypesRangeIsNoRecord) {
  const std::string path = scratch("counts");
  std::string err;
  {
    auto j = Journal::create(path, "abc", 100, &err);
    ASSERT_TRUE(j) << err;
    j->append(10, result(4, 0.25));
  }
  std::string good;
  {
    std::ifstream f(path);
    std::getline(f, good);  // header
    std::getline(f, good);  // "10 <outcome> <iterations> ..."
  }
  const std::size_t a = good.find(' ', good.find(' ') + 1) + 1, b = good.find(' ', a);
  auto with_iterations = [&](const std::string& id, const std::string& v) {
    return id + good.substr(good.find(' '), a - good.find(' ')) + v + good.substr(b) + "\n";
  };
  {
    std::ofstream f(path, std::ios::app);
    f << with_iterations("11", "0x1.9p+143") << with_iterations("12", "0x1.8p+0")
      << with_iterations("13", "nan") << with_iterations("14", "0x1p+2");
  }
  std::map<std::int64_t, EpisodeResult> done;
  ASSERT_TRUE(Journal::load(path, "abc", 100, &done, &err)) << err;
  EXPECT_EQ(done.count(11) + done.count(12) + done.count(13), 0u);  // 1e43, 1.5, NaN
  ASSERT_EQ(done.count(14), 1u);
  EXPECT_EQ(done[14].iterations, 4);
  fs::remove(path);
}

TEST(JournalFaults, AJournalOnAFullDeviceIsRefused) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  std::string err;
  // The header cannot be written: create() says so.
  EXPECT_FALSE(Journal::create("/dev/full", "abc", 10, &err));
  EXPECT_NE(err.find("cannot write the journal"), std::string::npos) << err;
}

// The file size limit restored (and SIGXFSZ's action) when the test ends, even when it fails.
struct FileSizeLimit {
  rlimit old{};
  struct sigaction old_action {};
  explicit FileSizeLimit(rlim_t bytes) {
    ::getrlimit(RLIMIT_FSIZE, &old);
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    ::sigaction(SIGXFSZ, &ignore, &old_action);  // a write past the limit fails with EFBIG
    rlimit r = old;
    r.rlim_cur = bytes;
    ::setrlimit(RLIMIT_FSIZE, &r);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &old);
    ::sigaction(SIGXFSZ, &old_action, nullptr);
  }
};

TEST(JournalFaults, AJournalWhoseWriteFailsStops) {
  const std::string path = scratch("full");
  std::string err;
  auto j = Journal::create(path, "abc", 10, &err);
  ASSERT_TRUE(j) << err;
  j->append(0, result(3, 0.1));
  j->append(1, result(4, 0.2));
  j->sync();  // lines are written in batches: these two now
  // The disk fills 10 bytes into the next line: it is torn, and the write fails.
  const auto whole = fs::file_size(path);
  {
    FileSizeLimit full(static_cast<rlim_t>(whole + 10));
    j->append(2, result(5, 0.3));
    j->sync();
  }
  EXPECT_EQ(fs::file_size(path), whole + 10);
  // Space again: a journal that went on would write episode 3 after the torn line (and
  // "2 0 5 0x1.9" + "3 0 ..." could read as a record); it writes nothing more.
  j->append(3, result(6, 0.4));
  j->sync();
  j.reset();
  EXPECT_EQ(fs::file_size(path), whole + 10);
  std::map<std::int64_t, EpisodeResult> done;
  ASSERT_TRUE(Journal::load(path, "abc", 10, &done, &err)) << err;
  EXPECT_EQ(done.size(), 2u);
  EXPECT_EQ(done.count(0) + done.count(1), 2u);
  fs::remove(path);
}

// Resumed results are the journal's numbers: every double comes back bit for bit, whatever its
// range (subnormals, the extremes, signed zeros) or kind (infinities, NaN).
TEST(JournalFaults, EveryMetricComesBackBitForBit) {
  std::vector<double> values = {0.0, -0.0, 1.0, -1.5, 0.1, 1e-300, -1e300,
                                std::numeric_limits<double>::denorm_min(),
                                -std::numeric_limits<double>::denorm_min(),
                                std::numeric_limits<double>::min(),
                                std::numeric_limits<double>::max(),
                                std::numeric_limits<double>::infinity(),
                                -std::numeric_limits<double>::infinity(),
                                std::numeric_limits<double>::quiet_NaN()};
  std::mt19937_64 rng(17);
  for (int i = 0; i < 2000; ++i) {  // any bit pattern: every exponent, subnormals, NaNs
    const std::uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    values.push_back(v);
  }
  auto same = [](double a, double b) {
    return std::isnan(a) ? std::isnan(b) : std::memcmp(&a, &b, sizeof a) == 0;
  };
  for (double v : values) {  // the text itself reads back through strtod, as load() reads it
    std::string text;
    append_hex_float(&text, v);
    ASSERT_EQ(text[0], ' ');
    char* end = nullptr;
    const double back = std::strtod(text.c_str() + 1, &end);
    ASSERT_EQ(*end, '\0') << text;
    EXPECT_TRUE(same(back, v)) << text;
  }
  const std::string path = scratch("exact");
  std::string err;
  const std::int64_t n = static_cast<std::int64_t>(values.size());
  {
    auto j = Journal::create(path, "abc", n, &err);
    ASSERT_TRUE(j) << err;
    for (std::int64_t i = 0; i < n; ++i) {
      EpisodeResult r = result(static_cast<int>(i), values[i]);
      r.max_camera_distance_m = -values[i];
      j->append(i, r);
    }
  }
  std::map<std::int64_t, EpisodeResult> done;
  ASSERT_TRUE(Journal::load(path, "abc", n, &done, &err)) << err;
  ASSERT_EQ(done.size(), values.size());
  for (std::int64_t i = 0; i < n; ++i) {
    EXPECT_EQ(done[i].iterations, i);
    EXPECT_TRUE(same(done[i].final_error_px, values[i])) << i;
    EXPECT_TRUE(same(done[i].final_true_error_px, values[i] / 2)) << i;
    EXPECT_TRUE(same(done[i].max_camera_distance_m, -values[i])) << i;
  }
  fs::remove(path);
}

// Lines wait in a batch for at most the syncing interval: a crash after the last episode of a
// slow sweep takes back nothing older (the journal's thread writes the batch without another
// append).
TEST(JournalFaults, AWaitingBatchIsWrittenWithoutAnotherAppend) {
  const std::string path = scratch("batch");
  std::string err;
  auto j = Journal::create(path, "abc", 10, &err);
  ASSERT_TRUE(j) << err;
  const auto header = fs::file_size(path);
  j->append(4, result(3, 0.1));
  bool written = false;
  for (int k = 0; k < 1000 && !written; ++k) {  // 10 s at most, on a loaded machine
    ::usleep(10000);
    written = fs::file_size(path) > header;
  }
  EXPECT_TRUE(written);
  std::map<std::int64_t, EpisodeResult> done;
  ASSERT_TRUE(Journal::load(path, "abc", 10, &done, &err)) << err;  // while j is still open
  EXPECT_EQ(done.count(4), 1u);
  j.reset();
  fs::remove(path);
}

TEST(JournalFaults, ADifferentSpecIsRefused) {
  const std::string path = scratch("sha");
  std::string err;
  { ASSERT_TRUE(Journal::create(path, "aaaaaaaaaaaaaaaa", 5, &err)); }
  std::map<std::int64_t, EpisodeResult> done;
  EXPECT_FALSE(Journal::load(path, "bbbbbbbbbbbbbbbb", 5, &done, &err));
  EXPECT_NE(err.find("the spec changed"), std::string::npos) << err;
  EXPECT_FALSE(Journal::load(path, "aaaaaaaaaaaaaaaa", 6, &done, &err));
  fs::remove(path);
}

// A journal written by a vsrun recording other metrics (one added to or removed from
// episode/metrics.csv since) holds records of another layout: it is refused, naming the journal
// and the metrics that differ, instead of every record being dropped and --resume quietly
// rerunning the whole sweep. The journal of an earlier format (no metric names) is refused too.
TEST(JournalFaults, AJournalOfOtherMetricsIsRefusedByName) {
  const std::string path = scratch("metrics");
  std::string err;
  {
    auto j = Journal::create(path, "abc", 10, &err);
    ASSERT_TRUE(j) << err;
    j->append(0, result(5, 0.25));
  }
  std::string text;
  ASSERT_TRUE(read_regular_file(path, &text, &err)) << err;
  const std::string header = text.substr(0, text.find('\n'));
  const std::string records = text.substr(text.find('\n'));
  std::string ours;  // the header's list of metrics, from the table
  for (const MetricInfo& m : metric_table()) ours += (ours.empty() ? "" : ",") + std::string(m.name);
  ASSERT_EQ(header, "vsbench-journal 3 abc 10 " + ours);
  std::map<std::int64_t, EpisodeResult> done;
  ASSERT_TRUE(Journal::load(path, "abc", 10, &done, &err)) << err;
  ASSERT_EQ(done.size(), 1u);

  const std::string last = metric_table().back().name;
  const std::string without_last = ours.substr(0, ours.rfind(','));
  struct Case { std::string header, says; };
  for (const Case& c : {Case{"vsbench-journal 3 abc 10 " + without_last, "lacks the metrics " + last},
                        Case{"vsbench-journal 3 abc 10 " + ours + ",old_metric_px",
                             "records metrics this vsrun does not (old_metric_px)"},
                        Case{"vsbench-journal 3 abc 10 " + last + "," + without_last, "another order"},
                        Case{"vsbench-journal 3 abc 10", "recording no metrics"},
                        Case{"vsbench-journal 2 abc 10", "has format 2"}}) {
    SCOPED_TRACE(c.header);
    std::ofstream(path, std::ios::trunc) << c.header << records;
    done.clear();
    err.clear();
    EXPECT_FALSE(Journal::load(path, "abc", 10, &done, &err));
    EXPECT_NE(err.find(path), std::string::npos) << err;
    EXPECT_NE(err.find(c.says), std::string::npos) << err;
    EXPECT_NE(err.find("rerun without --resume"), std::string::npos) << err;
    EXPECT_TRUE(done.empty());
  }
  fs::remove(path);
}

}  // namespace
}  // namespace vs
