// vsrun compare A B | A --controllers x,y: two control laws episode by episode, paired by grid
// cell and trial (same seeds, same noise draws), written as compare.csv, a one-page
// compare.md and a figure (cli/vsplot_lib/compare.py).
//   exit 0 written; 1 could not write; 2 usage error, a table that is not an episodes.csv,
//   missing controller, grids that do not pair or an output folder there without --force
//   (nothing written); 130/143 interrupted (nothing written).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>

#include "child_process.h"
#include "compare/paired_comparison.h"
#include "folder_readers.h"
#include "results/results_dir.h"
#include "spec/spec_yaml.h"
#include "subcommands.h"

namespace fs = std::filesystem;

namespace vs::cli {
namespace {

struct CompareArgs {
  std::vector<std::string> folders;  // one or two results folders
  std::string controllers;           // "x,y"
  std::string out;
  bool no_plots = false;
  bool force = false;
  const std::atomic<bool>* stop = nullptr;  // SIGINT, SIGTERM
};

bool stopped(const CompareArgs& a) { return a.stop && a.stop->load(); }

std::string num(double v) { return spec::format_number(v); }

std::string p_text(double p) {
  char buf[32];
  std::snprintf(buf, sizeof buf, p > 0 && p < 1e-4 ? "%.1e" : "%.4g", p);
  return buf;
}

std::string csv_of(const std::vector<Comparison>& pairs) {
  std::ostringstream os;
  const std::vector<MetricDifference>& m0 = pairs.front().cells.front().metrics;
  os << "a,b,task,magnitude,depth,sigma_px,n,success_rate_a,success_rate_b,d_success_rate";
  for (const MetricDifference& m : m0)
    os << ",mean_" << m.metric << "_a,mean_" << m.metric << "_b,d_mean_" << m.metric;
  os << ",a_only_success,b_only_success,mcnemar_p,wilcoxon_n,wilcoxon_w_plus,wilcoxon_p\n";
  for (const Comparison& c : pairs)
    for (const CellComparison& x : c.cells) {
      os << c.label_a << ',' << c.label_b << ',' << x.task << ',' << num(x.magnitude) << ','
         << x.depth << ',' << num(x.sigma_px) << ',' << x.n << ',' << num(x.success_a) << ','
         << num(x.success_b) << ',' << num(x.success_b - x.success_a);
      for (const MetricDifference& m : x.metrics)
        os << ',' << num(m.mean_a) << ',' << num(m.mean_b) << ',' << num(m.mean_b - m.mean_a);
      if (x.tested)
        os << ',' << x.a_only << ',' << x.b_only << ',' << num(x.mcnemar_p) << ','
           << x.iterations_test.n << ',' << num(x.iterations_test.w_plus) << ','
           << num(x.iterations_test.p);
      else
        os << ",,,,,,";
      os << '\n';
    }
  return os.str();
}

std::string md_of(const std::vector<Comparison>& pairs, const std::string& what) {
  std::ostringstream os;
  os << "# Comparison: " << what << "\n\n"
     << "Episodes paired by grid cell and trial (same seeds, so the same noise draws). "
        "Differences are B - A. On noisy cells: McNemar's exact test on success (discordant "
        "pairs), Wilcoxon's signed-rank test on iterations (exact); p < 0.05 is marked *.\n\n";
  for (const Comparison& c : pairs) {
    int cells = 0, noisy = 0, better = 0, worse = 0, faster = 0, slower = 0;
    double sa = 0, sb = 0;
    int n = 0;
    for (const CellComparison& x : c.cells) {
      ++cells;
      sa += x.success_a * x.n;
      sb += x.success_b * x.n;
      n += x.n;
      if (!x.tested) continue;
      ++noisy;
      if (x.mcnemar_p < 0.05) (x.success_b > x.success_a ? better : worse) += 1;
      if (x.iterations_test.p < 0.05) (x.metrics[0].mean_b < x.metrics[0].mean_a ? faster : slower) += 1;
    }
    os << "## A = " << c.label_a << ", B = " << c.label_b << "\n\n"
       << "- " << n << " paired episodes in " << cells << " cells (" << noisy << " noisy)\n"
       << "- success rate: A " << p_text(sa / n) << ", B " << p_text(sb / n) << "\n"
       << "- noisy cells where B succeeds significantly more / less often: " << better << " / "
       << worse << "\n"
       << "- noisy cells where B needs significantly fewer / more iterations: " << faster
       << " / " << slower << "\n\n";
    // The cells that differ most: by |d success|, then |d iterations|; at most 15 (one page).
    std::vector<const CellComparison*> order;
    for (const CellComparison& x : c.cells) order.push_back(&x);
    std::stable_sort(order.begin(), order.end(), [](const auto* p, const auto* q) {
      const double ds = std::abs(p->success_b - p->success_a), dq = std::abs(q->success_b - q->success_a);
      if (ds != dq) return ds > dq;
      return std::abs(p->metrics[0].mean_b - p->metrics[0].mean_a) >
             std::abs(q->metrics[0].mean_b - q->metrics[0].mean_a);
    });
    if (order.size() > 15) order.resize(15);
    os << "| magnitude | depth | sigma_px | n | success A | success B | McNemar p | iterations A | "
          "iterations B | Wilcoxon p |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const CellComparison* x : order) {
      os << "| " << num(x->magnitude) << " | " << x->depth << " | " << num(x->sigma_px) << " | "
         << x->n << " | " << p_text(x->success_a) << " | " << p_text(x->success_b) << " | "
         << (x->tested ? p_text(x->mcnemar_p) + (x->mcnemar_p < 0.05 ? " *" : "") : "-")
         << " | " << num(x->metrics[0].mean_a) << " | " << num(x->metrics[0].mean_b) << " | "
         << (x->tested ? p_text(x->iterations_test.p) + (x->iterations_test.p < 0.05 ? " *" : "")
                       : "-")
         << " |\n";
    }
    os << "\nEvery cell and metric: compare.csv. Figure: figures/compare.png.\n\n";
  }
  return os.str();
}

// --controllers x,y: the two names (empty when not given); 0, or the exit code.
int named_controllers(const CompareArgs& a, std::vector<std::string>* named) {
  if (!a.controllers.empty()) {
    std::stringstream ss(a.controllers);
    for (std::string c; std::getline(ss, c, ',');) named->push_back(c);
    if (named->size() != 2 || (*named)[0].empty() || (*named)[1].empty()) {
      std::cerr << "vsrun compare: --controllers takes two names, x,y\n";
      return 2;
    }
  } else if (a.folders.size() == 1) {
    std::cerr << "vsrun compare: one folder needs --controllers x,y\n";
    return 2;
  }
  return 0;
}

// The pairs of controllers compared: the named pair, or the names both tables share (the one
// controller of each, when each has one); 0, or the exit code.
int controller_pairs(const std::vector<std::string>& named, const EpisodeTable& ta,
                     const EpisodeTable& tb,
                     std::vector<std::pair<std::string, std::string>>* out) {
  std::vector<std::pair<std::string, std::string>>& pairs = *out;
  if (!named.empty()) {
    pairs.emplace_back(named[0], named[1]);
  } else {
    const std::vector<std::string> ca = table_controllers(ta), cb = table_controllers(tb);
    for (const std::string& c : ca)
      if (std::find(cb.begin(), cb.end(), c) != cb.end()) pairs.emplace_back(c, c);
    if (pairs.empty() && ca.size() == 1 && cb.size() == 1) pairs.emplace_back(ca[0], cb[0]);
    if (pairs.empty()) {
      std::cerr << "vsrun compare: the two folders share no controller name; say which with "
                   "--controllers x,y (x of the first, y of the second)\n";
      return 2;
    }
  }
  return 0;
}

// The comparison figure, drawn by vsplot_lib.compare into `folder` (the staging folder, so
// that it is part of the one atomic commit). A warning, not an error, when it cannot be
// drawn; false only when `stop` ended it.
bool draw_comparison_figure(const std::string& folder, const std::atomic<bool>* stop) {
  const std::string python = std::string(VS_SOURCE_DIR) + "/.venv/bin/python";
  if (!fs::exists(python)) {
    std::cerr << "vsrun: warning: figure skipped (no Python environment; run ./vs setup, or "
                 "pass --no-plots)\n";
    return true;
  }
  ChildOptions options;
  options.set_env = {"PYTHONPATH=" + std::string(VS_SOURCE_DIR) + "/cli"};
  options.stop = stop;
  const ChildStatus status = run_child({python, "-m", "vsplot_lib.compare", folder}, options);
  if (status.kind == ChildStatus::Kind::kStopped) return false;
  if (!status.ok())
    std::cerr << "vsrun: warning: the comparison figure failed (" << status.text()
              << "); compare.csv and compare.md are complete\n";
  return true;
}

// The tables of the folders given (one, or two), read as untrusted input; 0 or the exit code.
int read_tables(const CompareArgs& a, EpisodeTable* ta, EpisodeTable* tb) {
  std::string err;
  if (!read_compare_table(a.folders[0], ta, &err, a.stop) ||
      (a.folders.size() == 2 && !read_compare_table(a.folders[1], tb, &err, a.stop))) {
    std::cerr << "vsrun compare: " << err << '\n';
    return stopped(a) ? 130 : 2;
  }
  return 0;
}

// A folder's name, resolved as the kernel resolves its path (`R/L/..` is L's target's parent).
bool folder_name(const std::string& folder, fs::path* resolved) {
  std::string path, err;
  if (!resolve_parent(folder, &path, &err)) {
    std::cerr << "vsrun compare: " << err << '\n';
    return false;
  }
  *resolved = path;
  return true;
}

// compare.csv, compare.md and the figure, staged and put at `out` in one step (as vsrun SPEC
// writes its results: never through a link, an existing folder replaced only with --force).
int write_comparison(const CompareArgs& a, const fs::path& out,
                     const std::vector<Comparison>& results, const std::string& what) {
  if (const std::string problem = destination_problem(out.string()); !problem.empty()) {
    std::cerr << "vsrun compare: " << problem << '\n';
    return 2;
  }
  std::error_code ec;
  if (fs::exists(fs::symlink_status(out, ec)) && !a.force) {
    std::cerr << "vsrun compare: " << out.string() << " exists (use --force to replace it)\n";
    return 2;
  }
  ResultsDir dir(out.parent_path().string(), out.filename().string(), a.force);
  if (!dir.ok() || !dir.write("compare.csv", csv_of(results)) ||
      !dir.write("compare.md", md_of(results, what))) {
    std::cerr << "vsrun compare: " << dir.error() << '\n';
    return 1;
  }
  if (stopped(a) || (!a.no_plots && !draw_comparison_figure(dir.staging(), a.stop))) {
    std::cerr << "vsrun compare: interrupted: nothing written\n";
    return 130;
  }
  if (!dir.commit()) {
    std::cerr << "vsrun compare: " << dir.error() << '\n';
    return 1;
  }
  std::cout << "compare: " << what << " (" << results.size() << " pair"
            << (results.size() == 1 ? "" : "s") << ") -> " << out.string() << '\n';
  return 0;
}

int run_compare(const CompareArgs& a) {
  if (a.folders.empty() || a.folders.size() > 2) {
    std::cerr << "vsrun compare: give two results folders, or one with --controllers x,y\n";
    return 2;
  }
  std::vector<std::string> named;
  if (const int rc = named_controllers(a, &named)) return rc;
  fs::path folder_a, folder_b;
  if (!folder_name(a.folders[0], &folder_a) || !folder_name(a.folders.back(), &folder_b)) return 2;
  EpisodeTable ta, tb;
  if (const int rc = read_tables(a, &ta, &tb)) return rc;
  const EpisodeTable& second = a.folders.size() == 2 ? tb : ta;
  std::vector<std::pair<std::string, std::string>> pairs;
  if (const int rc = controller_pairs(named, ta, tb, &pairs)) return rc;
  std::vector<Comparison> results;
  const std::string base_a = folder_a.filename().string(), base_b = folder_b.filename().string();
  for (const auto& [x, y] : pairs) {
    Comparison c;
    std::string err;
    if (!compare_controllers(ta, x, second, y, &c, &err)) {
      std::cerr << "vsrun compare: " << err << '\n';
      return 2;
    }
    c.label_a = a.folders.size() == 2 ? base_a + ":" + x : x;
    c.label_b = a.folders.size() == 2 ? base_b + ":" + y : y;
    results.push_back(std::move(c));
    if (stopped(a)) return 130;
  }
  const std::string what = a.folders.size() == 2 ? base_a + " vs " + base_b
                                                 : base_a + ": " + named[0] + " vs " + named[1];
  fs::path out;
  if (a.out.empty())
    out = folder_a.parent_path() / ("compare_" + (a.folders.size() == 2
                                                      ? base_a + "_vs_" + base_b
                                                      : base_a + "_" + named[0] + "_vs_" + named[1]));
  else if (!folder_name(a.out, &out))
    return 2;
  return write_comparison(a, out, results, what);
}

}  // namespace

Subcommand add_compare_command(CLI::App& parent, const std::atomic<bool>* stop) {
  auto args = std::make_shared<CompareArgs>();
  args->stop = stop;
  CLI::App* app = parent.add_subcommand(
      "compare", "two control laws episode by episode: vsrun compare A B, or A --controllers x,y");
  app->add_option("folders", args->folders, "results folders (one or two)")->required();
  app->add_option("--controllers", args->controllers,
                  "x,y: controller x (of the first folder) against y (of the second, or the same)");
  app->add_option("--out", args->out, "output folder (default: compare_<A>_vs_<B> beside A)");
  app->add_flag("--no-plots", args->no_plots, "do not draw the figure");
  app->add_flag("--force", args->force, "replace an existing output folder");
  return {app, [args] { return run_compare(*args); }};
}

}  // namespace vs::cli
