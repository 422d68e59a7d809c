// Figures of a results folder, drawn by vsplot (cli/vsplot) after the results are committed.
#pragma once

#include <atomic>
#include <string>

namespace vs::cli {

enum class FiguresDrawn { kDrawn, kSkipped, kFailed, kInterrupted };

// Runs vsplot on `folder`: the environment's VSPLOT, a program run as `$VSPLOT FOLDER [-q]`,
// or else cli/vsplot with the project's .venv Python. When `stop` is set meanwhile (SIGINT,
// SIGTERM) vsplot is stopped within 0.1 s, and the folder gets FIGURES_INCOMPLETE.txt saying
// how to draw them again. Warnings go to stderr; the results are complete in every case.
FiguresDrawn draw_figures(const std::string& folder, bool quiet, const std::atomic<bool>* stop);

}  // namespace vs::cli
