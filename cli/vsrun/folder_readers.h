// The readers of `vsrun report` and `vsrun compare`: what they take from results folders,
// checked as untrusted input. Files are read by read_regular_file (results/file_io.h: regular
// files only, never through a link, bounded); every refusal names file:line and the column;
// `stop` (SIGINT, SIGTERM) is looked at between files and every few thousand rows, and a read
// it ended says "interrupted".
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "compare/paired_comparison.h"

namespace vs::cli {

// episodes.csv text as compare reads it: parse_episode_table's table, whose every row has a
// known outcome word, whole numbers >= 0 in trial, seed and the count metrics (iterations,
// wall_us), finite numbers in magnitude and sigma_px, and numbers (nan and inf included, as
// vsrun writes them) in the real metrics. False with "source:line: column 'x': ...".
bool parse_compare_table(const std::string& text, const std::string& source, EpisodeTable* out,
                         std::string* error, const std::atomic<bool>* stop = nullptr);

// FOLDER/episodes.csv, read and parsed as above.
bool read_compare_table(const std::string& folder, EpisodeTable* out, std::string* error,
                        const std::atomic<bool>* stop = nullptr);

// One results folder of a report: its manifest's name, version, paper section and
// description, and its expectations.csv rows (without the header).
struct ReportFolder {
  std::string name, paper, description, version;
  std::vector<std::vector<std::string>> rows;  // id,paper,claim,status,verdict,measured,selected[,reason]
};

// expectations.csv text: the header (id,paper,claim,status,verdict,measured,selected and
// optionally reason), then rows of exactly the header's fields, each verdict a word vsrun
// writes (pass, fail, known_difference, empty_selection), `selected` a whole number.
bool parse_expectations_csv(const std::string& text, const std::string& source,
                            std::vector<std::vector<std::string>>* rows, std::string* error);

// A ReportFolder from manifest.json text and expectations.csv text.
bool parse_report_folder(const std::string& manifest_text, const std::string& manifest_source,
                         const std::string& csv_text, const std::string& csv_source,
                         ReportFolder* out, std::string* error);

// The results folders directly under `root` holding both expectations.csv and manifest.json,
// in the paper's section order. Entries of `root` that are links are not followed (a warning
// names each); a folder's file that is a link, FIFO or device, or too large, is an error.
bool read_report_folders(const std::string& root, std::vector<ReportFolder>* out,
                         std::string* error, const std::atomic<bool>* stop = nullptr);

}  // namespace vs::cli
