// The commands around a run (report, compare, merge) treat a results folder as untrusted input:
// they read regular files only, never through a link, bounded, and stop when interrupted
// (results/file_io.h); they write whole files or folders atomically, never through a link
// (results/results_dir.h); their readers refuse malformed tables with file:line and the column
// (cli/vsrun/folder_readers.h); the programs they start get an argument vector and are stopped
// on an interrupt (cli/vsrun/child_process.h).
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "child_process.h"
#include "folder_readers.h"
#include "results/file_io.h"
#include "results/results_dir.h"

namespace vs {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

class Scratch : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("vs_commands_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  static void spit(const fs::path& p, const std::string& s) {
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << s;
  }
  static std::string slurp(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
  }
  fs::path root_;
};

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// --- Reading: regular files only, never through a link, bounded, interruptible.

using FileIo = Scratch;

TEST_F(FileIo, RefusesWhatIsNotARegularFileAtOnce) {
  spit(root_ / "victim", "secret");
  fs::create_symlink(root_ / "victim", root_ / "link_to_file");
  fs::create_symlink("/dev/zero", root_ / "link_to_zero");
  ASSERT_EQ(::mkfifo((root_ / "fifo").c_str(), 0644), 0);
  fs::create_directories(root_ / "folder");
  const struct {
    fs::path path;
    const char* why;
  } cases[] = {
      {root_ / "link_to_file", "symbolic link"},
      {root_ / "link_to_zero", "symbolic link"},
      {"/dev/zero", "not a regular file"},
      {root_ / "fifo", "not a regular file"},  // no writer: a blocking open would wait forever
      {root_ / "folder", "not a regular file"},
      {root_ / "absent", "No such file"},
  };
  for (const auto& c : cases) {
    std::string text, err;
    const Clock::time_point t0 = Clock::now();
    EXPECT_FALSE(read_regular_file(c.path.string(), &text, &err)) << c.path;
    EXPECT_NE(err.find(c.why), std::string::npos) << c.path << ": " << err;
    EXPECT_NE(err.find(c.path.string()), std::string::npos) << err;
    EXPECT_LT(seconds_since(t0), 0.1) << c.path;
    std::string hex;
    EXPECT_FALSE(sha256_of_regular_file(c.path.string(), &hex, &err)) << c.path;
  }
}

TEST_F(FileIo, SizeLimitAndInterrupt) {
  spit(root_ / "f", std::string(1000, 'x'));
  std::string text, err;
  EXPECT_TRUE(read_regular_file((root_ / "f").string(), &text, &err, 1000)) << err;
  EXPECT_EQ(text.size(), 1000u);
  EXPECT_FALSE(read_regular_file((root_ / "f").string(), &text, &err, 999));
  EXPECT_NE(err.find("larger than the limit of 999 bytes"), std::string::npos) << err;
  std::string hex;
  ASSERT_TRUE(sha256_of_regular_file((root_ / "f").string(), &hex, &err)) << err;
  EXPECT_EQ(hex, sha256_hex(std::string(1000, 'x')));
  const std::atomic<bool> stop{true};
  EXPECT_FALSE(read_regular_file((root_ / "f").string(), &text, &err, 1000, &stop));
  EXPECT_NE(err.find("interrupted"), std::string::npos) << err;
  EXPECT_FALSE(sha256_of_regular_file((root_ / "f").string(), &hex, &err, 1000, &stop));
}

TEST_F(FileIo, ABigReadStopsSoonAfterTheFlag) {
  // A sparse 2 GiB file: reading it whole takes seconds; the flag, set after 50 ms, ends it.
  const fs::path big = root_ / "big";
  { std::ofstream(big, std::ios::binary); }
  fs::resize_file(big, std::uint64_t{2} << 30);
  std::atomic<bool> stop{false};
  std::thread setter([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    stop = true;
  });
  std::string hex, err;
  const Clock::time_point t0 = Clock::now();
  EXPECT_FALSE(sha256_of_regular_file(big.string(), &hex, &err, kMaxResultsTableBytes, &stop));
  setter.join();
  EXPECT_NE(err.find("interrupted"), std::string::npos) << err;
  EXPECT_LT(seconds_since(t0), 0.05 + 0.5);
}

// --- Writing: whole, atomic, never through a link, replacing only when asked.

using AtomicFile = Scratch;

TEST_F(AtomicFile, WritesReplacesOnlyWhenAskedAndNeverThroughALink) {
  spit(root_ / "victim", "precious");
  const struct {
    const char* name;
    std::function<void(const fs::path&)> make;  // what is at the destination before
    bool replace, written;
    const char* why;                             // of a refusal
  } cases[] = {
      {"absent", [](const fs::path&) {}, false, true, ""},
      {"file", [](const fs::path& p) { spit(p, "old"); }, false, false, "already exists (use --force"},
      {"file_forced", [](const fs::path& p) { spit(p, "old"); }, true, true, ""},
      {"link", [&](const fs::path& p) { fs::create_symlink(root_ / "victim", p); }, false, false,
       "symbolic link"},
      {"link_forced", [&](const fs::path& p) { fs::create_symlink(root_ / "victim", p); }, true,
       false, "symbolic link"},
      {"dangling_forced", [&](const fs::path& p) { fs::create_symlink(root_ / "nowhere", p); },
       true, false, "symbolic link"},
      {"folder_forced", [](const fs::path& p) { fs::create_directories(p); }, true, false,
       "not a regular file"},
  };
  for (const auto& c : cases) {
    const fs::path dest = root_ / c.name;
    c.make(dest);
    std::string err;
    bool refused = false;
    EXPECT_EQ(write_file_atomically(dest.string(), "new", c.replace, &err, &refused), c.written)
        << c.name << ": " << err;
    if (c.written) {
      EXPECT_EQ(slurp(dest), "new") << c.name;
    } else {
      EXPECT_TRUE(refused) << c.name;
      EXPECT_NE(err.find(c.why), std::string::npos) << c.name << ": " << err;
    }
    EXPECT_EQ(slurp(root_ / "victim"), "precious") << c.name;
  }
  EXPECT_FALSE(fs::exists(root_ / "nowhere"));
  for (const auto& e : fs::directory_iterator(root_))  // no staged file left behind
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

TEST_F(AtomicFile, ResolveParentFollowsLinksAsTheKernelDoes) {
  // P/L -> Q/sub: P/L/.. is Q to open(2), P to a text normalization.
  fs::create_directories(root_ / "P");
  fs::create_directories(root_ / "Q" / "sub");
  fs::create_symlink(root_ / "Q" / "sub", root_ / "P" / "L");
  const fs::path real_q = fs::canonical(root_ / "Q");
  std::string resolved, err;
  for (const std::string given : {"P/L/../name", "P/L/../name/", "P/L/../name//"}) {
    ASSERT_TRUE(resolve_parent((root_ / given).string(), &resolved, &err)) << err;
    EXPECT_EQ(resolved, (real_q / "name").string()) << given;
  }
  ASSERT_TRUE(resolve_parent((root_ / "P/new/deeper/name").string(), &resolved, &err)) << err;
  EXPECT_EQ(resolved, (fs::canonical(root_ / "P") / "new/deeper/name").string());
  for (const std::string bad : {"P/..", "P/.", "..", ".", ""}) {
    EXPECT_FALSE(resolve_parent(bad.empty() ? bad : (root_ / bad).string(), &resolved, &err)) << bad;
    EXPECT_NE(err.find("not a folder name"), std::string::npos) << bad << ": " << err;
  }
}

// --- compare's reader: episodes.csv rows with words and numbers vsrun writes.

const char* const kEpisodesHeader =
    "controller,task,magnitude,depth,sigma_px,trial,seed,outcome,iterations,final_error_px,wall_us\n";
const char* const kEpisodesRow =
    "ibvs,optical_axis_rotation,30,true_depth,0.5,0,18446744073709551615,converged,17,0.25,88\n";

TEST(CompareReader, RefusesWhatVsrunDoesNotWriteWithLineAndColumn) {
  // Line 3 (the second row) is the one changed: column -> its text.
  const struct {
    int column;
    const char* text;
    const char* column_name;
    const char* why;
  } cases[] = {
      {8, "nan", "iterations", "not a whole number >= 0"},
      {8, "-1", "iterations", "not a whole number >= 0"},
      {8, "2.5", "iterations", "not a whole number >= 0"},
      {8, "", "iterations", "not a whole number >= 0"},
      {7, "winning", "outcome", "not an outcome vsrun writes"},
      {7, "", "outcome", "not an outcome vsrun writes"},
      {2, "inf", "magnitude", "not a finite number"},
      {4, "nan", "sigma_px", "not a finite number"},
      {5, "x", "trial", "not a whole number >= 0"},
      {6, "-3", "seed", "not a whole number >= 0"},
      {6, "18446744073709551616", "seed", "not a whole number >= 0"},  // 2^64
      {6, "+3", "seed", "not a whole number >= 0"},
      {9, "1.5e", "final_error_px", "not a number"},
      {10, "inf", "wall_us", "not a whole number >= 0"},
  };
  for (const auto& c : cases) {
    std::string row = kEpisodesRow;
    std::vector<std::string> fields;
    std::string field;
    for (char ch : row.substr(0, row.size() - 1)) {
      if (ch == ',') fields.push_back(field), field.clear();
      else field += ch;
    }
    fields.push_back(field);
    fields[c.column] = c.text;
    std::string changed;
    for (std::size_t i = 0; i < fields.size(); ++i) changed += (i ? "," : "") + fields[i];
    EpisodeTable t;
    std::string err;
    EXPECT_FALSE(cli::parse_compare_table(std::string(kEpisodesHeader) + kEpisodesRow + changed + "\n",
                                          "a/episodes.csv", &t, &err))
        << c.column_name << "=" << c.text;
    EXPECT_NE(err.find(std::string("a/episodes.csv:3: column '") + c.column_name + "'"),
              std::string::npos)
        << err;
    EXPECT_NE(err.find(c.why), std::string::npos) << err;
  }
}

TEST(CompareReader, AcceptsWhatVsrunWrites) {
  EpisodeTable t;
  std::string err;
  // Real metrics may be nan or inf (a feature lost), blank lines are skipped, and every
  // outcome word is one.
  const std::string text = std::string(kEpisodesHeader) + kEpisodesRow + "\n" +
                           "ibvs,optical_axis_rotation,30,true_depth,0.5,1,12346,feature_lost,3,nan,90\n"
                           "ibvs,optical_axis_rotation,30,true_depth,0.5,2,12347,steady,4,inf,91\n";
  ASSERT_TRUE(cli::parse_compare_table(text, "a/episodes.csv", &t, &err)) << err;
  EXPECT_EQ(t.rows.size(), 3u);
  const std::atomic<bool> stop{true};
  EXPECT_FALSE(cli::parse_compare_table(text, "a/episodes.csv", &t, &err, &stop));
  EXPECT_NE(err.find("interrupted"), std::string::npos) << err;
}

// --- report's reader: expectations.csv and the folders under a root.

const char* const kExpectationsHeader = "id,paper,claim,status,verdict,measured,selected,reason\n";

TEST(ReportReader, RefusesMalformedExpectationsWithTheLine) {
  const struct {
    std::string text, message;
  } cases[] = {
      {std::string(kExpectationsHeader) + "x\n", "e.csv:2: 1 fields, the header has 8"},  // was a crash
      {std::string(kExpectationsHeader) + "a,4.1,c,expected,pass,m,1\n", "e.csv:2: 7 fields"},
      {std::string(kExpectationsHeader) + "a,4.1,\"two\nlines\",expected,pass,m,1,\nb\n",
       "e.csv:4: 1 fields"},
      {std::string(kExpectationsHeader) + "a,4.1,c,expected,maybe,m,1,\n", "e.csv:2: column 'verdict'"},
      {std::string(kExpectationsHeader) + "a,4.1,c,expected,pass,m,-1,\n", "e.csv:2: column 'selected'"},
      {std::string(kExpectationsHeader) + "a,4.1,c,expected,pass,m,,\n", "e.csv:2: column 'selected'"},
      {"x\n", "e.csv:1: not an expectations.csv"},
      {"", "e.csv:1: not an expectations.csv"},
      {"id,paper,claim,status,verdict,measured\n", "e.csv:1: not an expectations.csv"},
  };
  for (const auto& c : cases) {
    std::vector<std::vector<std::string>> rows;
    std::string err;
    EXPECT_FALSE(cli::parse_expectations_csv(c.text, "e.csv", &rows, &err)) << c.text;
    EXPECT_NE(err.find(c.message), std::string::npos) << c.text << "\n-> " << err;
  }
  std::vector<std::vector<std::string>> rows;
  std::string err;
  ASSERT_TRUE(cli::parse_expectations_csv(
      std::string(kExpectationsHeader) + "a,4.1,\"c, quoted\",expected,known_difference,m,3,why\n",
      "e.csv", &rows, &err))
      << err;
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0][2], "c, quoted");
}

using ReportFolders = Scratch;

TEST_F(ReportFolders, LinksFifosAndDevicesAreRefusedAtOnce) {
  const std::string csv = std::string(kExpectationsHeader) + "a,4.1,c,expected,pass,m,1,\n";
  spit(root_ / "victim.json", "{}");
  const struct {
    const char* name;
    std::function<void(const fs::path&)> make_manifest;
    const char* why;
  } cases[] = {
      {"zero", [](const fs::path& m) { fs::create_symlink("/dev/zero", m); }, "symbolic link"},
      {"link", [&](const fs::path& m) { fs::create_symlink(root_ / "victim.json", m); }, "symbolic link"},
      {"fifo", [](const fs::path& m) { ASSERT_EQ(::mkfifo(m.c_str(), 0644), 0); }, "not a regular file"},
  };
  for (const auto& c : cases) {
    const fs::path r = root_ / c.name;
    spit(r / "s" / "expectations.csv", csv);
    c.make_manifest(r / "s" / "manifest.json");
    std::vector<cli::ReportFolder> folders;
    std::string err;
    const Clock::time_point t0 = Clock::now();
    EXPECT_FALSE(cli::read_report_folders(r.string(), &folders, &err)) << c.name;
    EXPECT_LT(seconds_since(t0), 0.5) << c.name;
    EXPECT_NE(err.find((r / "s" / "manifest.json").string()), std::string::npos) << err;
    EXPECT_NE(err.find(c.why), std::string::npos) << c.name << ": " << err;
  }
  // A linked results folder is not followed (a warning says so): nothing to report here.
  fs::create_directories(root_ / "linked");
  fs::create_directory_symlink(root_ / "zero" / "s", root_ / "linked" / "s");
  std::vector<cli::ReportFolder> folders;
  std::string err;
  EXPECT_TRUE(cli::read_report_folders((root_ / "linked").string(), &folders, &err)) << err;
  EXPECT_TRUE(folders.empty());
  const std::atomic<bool> stop{true};
  EXPECT_FALSE(cli::read_report_folders((root_ / "zero").string(), &folders, &err, &stop));
  EXPECT_NE(err.find("interrupted"), std::string::npos) << err;
}

// --- Child processes: an argument vector, and stopped on an interrupt within half a second.

TEST(ChildProcess, ArgumentsAreNeverReadByAShell) {
  std::string out;
  cli::ChildOptions o;
  o.search_path = true;
  o.stdout_text = &out;
  o.set_env = {"VS_CHILD_TEST=a'b"};
  const std::string hostile = "x';touch pwned;'y $(touch pwned2) `touch pwned3`";
  cli::ChildStatus s = cli::run_child({"printf", "%s|%s", hostile, "second"}, o);
  EXPECT_TRUE(s.ok()) << s.text();
  EXPECT_EQ(out, hostile + "|second");
  out.clear();
  s = cli::run_child({"printenv", "VS_CHILD_TEST"}, o);
  EXPECT_TRUE(s.ok()) << s.text();
  EXPECT_EQ(out, "a'b\n");
  s = cli::run_child({"/nonexistent/program"}, cli::ChildOptions{});
  EXPECT_EQ(s.kind, cli::ChildStatus::Kind::kNotStarted);
  s = cli::run_child({"false"}, o);
  EXPECT_EQ(s.kind, cli::ChildStatus::Kind::kExited);
  EXPECT_EQ(s.code, 1);
}

TEST(ChildProcess, StoppedOnTheFlagEvenWhenItIgnoresSigterm) {
  for (const bool ignores_term : {false, true}) {
    std::atomic<bool> stop{false};
    cli::ChildOptions o;
    o.stop = &stop;
    // A program that sleeps 10 s, ignoring SIGTERM in the second case (an argument vector:
    // the shell here is the program under test's stand-in, not a way of starting it).
    const std::vector<std::string> argv =
        ignores_term ? std::vector<std::string>{"/bin/sh", "-c", "trap '' TERM; sleep 10; sleep 10"}
                     : std::vector<std::string>{"/bin/sleep", "10"};
    std::thread setter([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      stop = true;
    });
    const Clock::time_point t0 = Clock::now();
    const cli::ChildStatus s = cli::run_child(argv, o);
    setter.join();
    EXPECT_EQ(s.kind, cli::ChildStatus::Kind::kStopped) << s.text();
    EXPECT_LT(seconds_since(t0), 0.1 + 0.5) << "ignores SIGTERM: " << ignores_term;
  }
}

}  // namespace
}  // namespace vs
