// `vsrun report RESULTS_ROOT [-o FILE]`: the reproduction report from the expectations.csv of
// every results folder under RESULTS_ROOT: one row per finding of the paper, with what vsbench
// measured, its verdict and, for known differences, the reason. Written to
// RESULTS_ROOT/REPRODUCTION.md unless -o says otherwise (scripts/reproduce.sh writes the
// repository's docs/REPRODUCTION.md with -o); the report names the command that made it.
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "expect_io.h"
#include "results/manifest.h"
#include "subcommands.h"

namespace fs = std::filesystem;

namespace vs::cli {

namespace {

struct Folder {
  std::string name, paper, description, version;
  std::vector<std::vector<std::string>> rows;  // expectations.csv without the header
};

std::string read_file(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string cell(std::string s) {  // markdown table cell
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\|";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out;
}

// Sort key for section strings like "4.10" vs "4.9": numeric per component.
std::vector<int> section_key(const std::string& s) {
  std::vector<int> k;
  std::stringstream ss(s);
  std::string part;
  while (std::getline(ss, part, '.')) {
    try {
      k.push_back(std::stoi(part));
    } catch (...) {
      k.push_back(1 << 20);
    }
  }
  return k;
}

// A finding's name in the report: its claim, or its id when the spec gave no claim.
const std::string& claim_of(const std::vector<std::string>& row) {
  return row[2].empty() ? row[0] : row[2];
}

std::string shell_word(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789/._-+=:,") == std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// The results folders under `root` that hold an expectations.csv, in the paper's section order;
// returns 0, or the exit code (a manifest or table that cannot be read).
int read_folders(const std::string& root, std::vector<Folder>* out) {
  std::vector<Folder> folders;
  std::error_code ec;
  if (!fs::is_directory(root, ec)) {
    std::cerr << "vsrun report: " << root << " is not a folder\n";
    return 2;
  }
  for (const auto& entry : fs::directory_iterator(root, ec)) {
    const fs::path csv = entry.path() / "expectations.csv";
    const fs::path manifest = entry.path() / "manifest.json";
    if (!fs::exists(csv) || !fs::exists(manifest)) continue;
    Folder f;
    Manifest m;
    std::string why;
    if (!read_manifest(read_file(manifest), manifest.string(), &m, &why)) {
      std::cerr << "vsrun report: " << why << '\n';
      return 2;
    }
    f.name = m.name;
    f.version = m.version;
    // The resolved spec's paper section and description (empty when it has none).
    const auto text = [&](const char* key) {
      const auto it = m.spec.find(key);
      return it != m.spec.end() && it->is_string() ? it->get<std::string>() : std::string();
    };
    f.paper = text("paper");
    f.description = text("description");
    auto rows = parse_csv(read_file(csv));
    if (rows.empty() || rows[0].size() < 7 || rows[0][0] != "id") {
      std::cerr << "vsrun report: " << csv.string() << " is not an expectations.csv\n";
      return 2;
    }
    f.rows.assign(rows.begin() + 1, rows.end());
    folders.push_back(std::move(f));
  }
  std::sort(folders.begin(), folders.end(), [](const Folder& a, const Folder& b) {
    const auto ka = section_key(a.paper), kb = section_key(b.paper);
    return ka != kb ? ka < kb : a.name < b.name;
  });
  *out = std::move(folders);
  return 0;
}

// The report's findings.
struct Report {
  std::string markdown;
  int findings = 0, failed = 0;
};

Report report_of(const std::vector<Folder>& folders, const std::string& command) {
  std::map<std::string, int> totals;
  int all = 0;
  std::ostringstream body, known;
  for (const Folder& f : folders) {
    body << "\n## " << (f.paper.empty() ? "" : "Section " + f.paper + ": ") << f.name << "\n\n";
    if (!f.description.empty()) body << f.description << "\n\n";
    body << "| section | claim | vsbench measured | verdict |\n|---|---|---|---|\n";
    for (const auto& r : f.rows) {
      const std::string& verdict = r[4];
      std::string shown = verdict;
      if (verdict == "known_difference") shown = "known difference";
      body << "| " << cell(r[1]) << " | " << cell(claim_of(r)) << " | " << cell(r[5]) << " (" << r[6]
           << " episodes) | " << shown << " |\n";
      ++totals[verdict];
      ++all;
      if (verdict == "known_difference" && r.size() > 7)
        known << "- **" << cell(r[1].empty() ? f.name : r[1]) << "**, " << cell(claim_of(r)) << ": "
              << cell(r[7]) << " (measured: " << cell(r[5]) << ")\n";
    }
  }

  std::ostringstream out;
  out << "# Reproduction report\n\n"
      << "Generated by `" << command << "` from the `expectations.csv` of each results folder"
         " (the specs under `specs/paper/`, run with `vsrun specs/paper/*.yaml`). Each row is one"
         " finding of Gans, Hutchinson & Corke (2003) written as an expectation in the section's"
         " spec; *known difference* marks a finding vsbench does not reproduce, with the reason"
         " (an ambiguity or contradiction of the paper, or a number the halting rules make"
         " impossible). Do not edit by hand: rerun the specs and the command.\n\n"
      << "**Totals:** " << all << " findings: " << totals["pass"] << " reproduced, "
      << totals["fail"] << " failed, " << totals["known_difference"] << " known differences"
      << (totals["empty_selection"] ? ", " + std::to_string(totals["empty_selection"]) + " empty selections" : "")
      << ".\n";
  if (!known.str().empty()) out << "\n## Where vsbench and the paper part ways\n\n" << known.str();
  out << body.str();

  return {out.str(), all, totals["fail"]};
}

int run_report(const std::string& root, const std::string& output_opt) {
  // The default output lives with the results it reports on, never in the repository.
  const std::string output =
      output_opt.empty() ? (fs::path(root) / "REPRODUCTION.md").string() : output_opt;
  const std::string command = "vsrun report " + shell_word(root) +
                              (output_opt.empty() ? "" : " -o " + shell_word(output_opt));
  std::vector<Folder> folders;
  if (const int rc = read_folders(root, &folders)) return rc;
  if (folders.empty()) {
    std::cerr << "vsrun report: no results folder with expectations.csv under " << root << '\n';
    return 2;
  }
  const Report report = report_of(folders, command);
  if (output.empty() || output == "-") {
    std::cout << report.markdown;
  } else {
    errno = 0;
    std::ofstream f(output, std::ios::binary);
    f << report.markdown;
    f.flush();
    if (!f) {
      std::cerr << "vsrun report: cannot write " << output << ": "
                << (errno ? std::strerror(errno) : "unknown error") << '\n';
      return 1;
    }
    std::cout << "wrote " << output << " (" << report.findings << " findings from " << folders.size()
              << " results folders): " << command << "\n";
  }
  return report.failed ? 3 : 0;
}

}  // namespace

Subcommand add_report_command(CLI::App& parent) {
  auto* app = parent.add_subcommand("report", "write the reproduction report from results folders");
  auto root = std::make_shared<std::string>("results");
  auto output = std::make_shared<std::string>();
  app->add_option("root", *root, "folder holding results/<name>/ folders")->capture_default_str();
  app->add_option("-o,--output,--out", *output,
                  "markdown file to write ('-' for stdout; default ROOT/REPRODUCTION.md)");
  return {app, [root, output] { return run_report(*root, *output); }};
}

}  // namespace vs::cli
