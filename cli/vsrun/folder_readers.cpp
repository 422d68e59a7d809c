#include "folder_readers.h"

#include <sys/stat.h>

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "episode/metrics.h"
#include "episode/outcome.h"
#include "expect_io.h"
#include "results/file_io.h"
#include "results/manifest.h"

namespace fs = std::filesystem;

namespace vs::cli {

namespace {

// Rows between looks at the interrupt flag: a few thousand rows take well under a millisecond.
constexpr std::size_t kRowsPerStopCheck = 4096;

bool stopped(const std::atomic<bool>* stop) { return stop && stop->load(); }

// What a column of episodes.csv must hold.
enum class Cell { kText, kOutcome, kWhole, kFinite, kNumber };

Cell cell_kind(const std::string& column) {
  if (column == "outcome") return Cell::kOutcome;
  if (column == "trial" || column == "seed") return Cell::kWhole;
  if (column == "magnitude" || column == "sigma_px") return Cell::kFinite;
  for (const MetricInfo& m : metric_table())
    if (column == m.name) return m.type == MetricType::kReal ? Cell::kNumber : Cell::kWhole;
  return Cell::kText;  // controller, task, depth, and columns of other vsrun versions
}

// "" when `text` is what `kind` asks for, else what it should have been.
std::string cell_problem(Cell kind, const std::string& text) {
  if (kind == Cell::kText) return "";
  if (kind == Cell::kOutcome) {
    Outcome o;
    return parse_outcome(text, &o) ? "" : "not an outcome vsrun writes";
  }
  if (kind == Cell::kWhole) {  // digits only, as vsrun writes counts and seeds (up to 2^64 - 1)
    std::uint64_t v = 0;
    const char* end = text.data() + text.size();
    const auto r = std::from_chars(text.data(), end, v);
    return !text.empty() && r.ec == std::errc() && r.ptr == end ? "" : "not a whole number >= 0";
  }
  char* end = nullptr;
  const double v = text.empty() ? 0 : std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) return "not a number";
  if (kind == Cell::kFinite && !std::isfinite(v)) return "not a finite number";
  return "";
}

// The line (from 1) of every row parse_episode_table keeps: the non-empty lines after the first.
std::vector<std::size_t> row_lines(const std::string& text) {
  std::vector<std::size_t> lines;
  std::size_t line = 0;
  for (std::size_t pos = 0; pos <= text.size();) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) eol = text.size();
    ++line;
    if (line > 1 && eol > pos) lines.push_back(line);
    pos = eol + 1;
  }
  return lines;
}

}  // namespace

bool parse_compare_table(const std::string& text, const std::string& source, EpisodeTable* out,
                         std::string* error, const std::atomic<bool>* stop) {
  if (!parse_episode_table(text, source, out, error, stop)) return false;
  std::vector<Cell> kinds;
  for (const std::string& c : out->columns) kinds.push_back(cell_kind(c));
  const std::vector<std::size_t> lines = row_lines(text);
  for (std::size_t r = 0; r < out->rows.size(); ++r) {
    if (r % kRowsPerStopCheck == 0 && stopped(stop)) {
      *error = source + ": interrupted";
      return false;
    }
    for (std::size_t c = 0; c < kinds.size(); ++c) {
      const std::string why = cell_problem(kinds[c], out->rows[r][c]);
      if (why.empty()) continue;
      *error = source + ":" + std::to_string(r < lines.size() ? lines[r] : 0) + ": column '" +
               out->columns[c] + "': '" + out->rows[r][c].substr(0, 40) + "' is " + why;
      return false;
    }
  }
  return true;
}

bool read_compare_table(const std::string& folder, EpisodeTable* out, std::string* error,
                        const std::atomic<bool>* stop) {
  const std::string path = (fs::path(folder) / "episodes.csv").string();
  std::string text;
  if (!read_regular_file(path, &text, error, kMaxResultsTableBytes, stop)) {
    if (!stopped(stop)) *error += " (expected a results folder with episodes.csv)";
    return false;
  }
  return parse_compare_table(text, path, out, error, stop);
}

bool parse_expectations_csv(const std::string& text, const std::string& source,
                            std::vector<std::vector<std::string>>* rows, std::string* error) {
  static const char* const kHeader[] = {"id", "paper", "claim", "status", "verdict", "measured",
                                        "selected", "reason"};
  std::vector<int> lines;
  std::vector<std::vector<std::string>> all = parse_csv(text, &lines);
  const auto header_ok = [&] {
    if (all.empty() || all[0].size() < 7 || all[0].size() > 8) return false;
    for (std::size_t i = 0; i < all[0].size(); ++i)
      if (all[0][i] != kHeader[i]) return false;
    return true;
  };
  if (!header_ok()) {
    *error = source + ":1: not an expectations.csv (expected the header "
                      "id,paper,claim,status,verdict,measured,selected,reason)";
    return false;
  }
  const std::size_t width = all[0].size();
  for (std::size_t r = 1; r < all.size(); ++r) {
    const std::string at = source + ":" + std::to_string(lines[r]) + ": ";
    const std::vector<std::string>& row = all[r];
    if (row.size() != width) {
      *error = at + std::to_string(row.size()) + " fields, the header has " + std::to_string(width);
      return false;
    }
    const std::string& v = row[4];
    if (v != "pass" && v != "fail" && v != "known_difference" && v != "empty_selection") {
      *error = at + "column 'verdict': '" + v.substr(0, 40) +
               "' is not pass, fail, known_difference or empty_selection";
      return false;
    }
    if (row[6].empty() || row[6].size() > 18 ||
        row[6].find_first_not_of("0123456789") != std::string::npos) {
      *error = at + "column 'selected': '" + row[6].substr(0, 40) + "' is not a whole number >= 0";
      return false;
    }
  }
  rows->assign(all.begin() + 1, all.end());
  return true;
}

bool parse_report_folder(const std::string& manifest_text, const std::string& manifest_source,
                         const std::string& csv_text, const std::string& csv_source,
                         ReportFolder* out, std::string* error) {
  Manifest m;
  if (!read_manifest(manifest_text, manifest_source, &m, error)) return false;
  out->name = m.name;
  out->version = m.version;
  // The resolved spec's paper section and description (empty when it has none).
  const auto text = [&](const char* key) {
    const auto it = m.spec.find(key);
    return it != m.spec.end() && it->is_string() ? it->get<std::string>() : std::string();
  };
  out->paper = text("paper");
  out->description = text("description");
  return parse_expectations_csv(csv_text, csv_source, &out->rows, error);
}

namespace {

// Sort key for section strings like "4.10" vs "4.9": numeric per component.
std::vector<int> section_key(const std::string& s) {
  std::vector<int> k;
  std::stringstream ss(s);
  std::string part;
  while (std::getline(ss, part, '.')) {
    const bool digits = !part.empty() && part.size() < 9 &&
                        part.find_first_not_of("0123456789") == std::string::npos;
    k.push_back(digits ? std::atoi(part.c_str()) : 1 << 30);
  }
  return k;
}

bool present(const fs::path& p) {  // without following a link: a link is present
  struct stat st {};
  return ::lstat(p.c_str(), &st) == 0;
}

// One entry of the root: 1 read, 0 not a results folder with expectations, -1 error.
int read_entry(const fs::directory_entry& entry, std::vector<ReportFolder>* out,
               std::string* error, const std::atomic<bool>* stop) {
  std::error_code ec;
  const fs::file_status st = entry.symlink_status(ec);
  if (fs::is_symlink(st)) {
    std::cerr << "vsrun report: warning: " << entry.path().string()
              << " is a symbolic link: not read (vsrun reads no links)\n";
    return 0;
  }
  if (!fs::is_directory(st)) return 0;
  const fs::path csv = entry.path() / "expectations.csv";
  const fs::path manifest = entry.path() / "manifest.json";
  if (!present(csv) || !present(manifest)) return 0;
  std::string csv_text, manifest_text;
  ReportFolder f;
  if (!read_regular_file(manifest.string(), &manifest_text, error, kMaxResultsMetadataBytes, stop) ||
      !read_regular_file(csv.string(), &csv_text, error, kMaxResultsMetadataBytes, stop) ||
      !parse_report_folder(manifest_text, manifest.string(), csv_text, csv.string(), &f, error))
    return -1;
  out->push_back(std::move(f));
  return 1;
}

}  // namespace

bool read_report_folders(const std::string& root, std::vector<ReportFolder>* out,
                         std::string* error, const std::atomic<bool>* stop) {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) {
    *error = root + " is not a folder";
    return false;
  }
  std::vector<ReportFolder> folders;
  fs::directory_iterator it(root, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    if (stopped(stop)) {
      *error = root + ": interrupted";
      return false;
    }
    if (read_entry(*it, &folders, error, stop) < 0) return false;
  }
  if (ec) {
    *error = "cannot list " + root + ": " + ec.message();
    return false;
  }
  std::sort(folders.begin(), folders.end(), [](const ReportFolder& a, const ReportFolder& b) {
    const auto ka = section_key(a.paper), kb = section_key(b.paper);
    return ka != kb ? ka < kb : a.name < b.name;
  });
  *out = std::move(folders);
  return true;
}

}  // namespace vs::cli
