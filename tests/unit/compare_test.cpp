// vsrun compare's statistics and pairing: McNemar's and Wilcoxon's exact tests against values
// worked out by hand and against brute-force enumeration of the sign assignments; episodes
// paired by cell and trial, mismatched grids refused.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "compare/paired_comparison.h"
#include "compare/paired_tests.h"

namespace vs {
namespace {

TEST(PairedTests, McNemarExactKnownValues) {
  // b = 1, c = 9: 2 P(X <= 1), X ~ B(10, 1/2) = 2 (1 + 10) / 1024.
  EXPECT_DOUBLE_EQ(mcnemar_exact_p(1, 9), 22.0 / 1024);
  EXPECT_DOUBLE_EQ(mcnemar_exact_p(9, 1), 22.0 / 1024);
  EXPECT_DOUBLE_EQ(mcnemar_exact_p(0, 5), 2.0 / 32);
  EXPECT_DOUBLE_EQ(mcnemar_exact_p(3, 3), 1.0);   // capped at 1
  EXPECT_DOUBLE_EQ(mcnemar_exact_p(0, 0), 1.0);   // no discordant pair
  // b = 2, c = 8: 2 (1 + 10 + 45) / 1024.
  EXPECT_NEAR(mcnemar_exact_p(2, 8), 112.0 / 1024, 1e-15);
  // Large n stays finite and tiny: 0 vs 400 discordant pairs, p = 2^-399.
  EXPECT_NEAR(std::log2(mcnemar_exact_p(0, 400)), -399.0, 1e-9);
}

// Two-sided p by enumerating every sign assignment of the (mean) ranks.
double brute_force_p(const std::vector<double>& d) {
  std::vector<double> nz;
  for (double x : d)
    if (x != 0) nz.push_back(x);
  const int n = static_cast<int>(nz.size());
  std::vector<double> rank(n);
  for (int i = 0; i < n; ++i) {
    int less = 0, equal = 0;
    for (int j = 0; j < n; ++j) {
      less += std::abs(nz[j]) < std::abs(nz[i]);
      equal += std::abs(nz[j]) == std::abs(nz[i]);
    }
    rank[i] = less + (equal + 1) / 2.0;
  }
  double w = 0;
  for (int i = 0; i < n; ++i)
    if (nz[i] > 0) w += rank[i];
  double below = 0, above = 0;
  for (int mask = 0; mask < (1 << n); ++mask) {
    double s = 0;
    for (int i = 0; i < n; ++i)
      if (mask >> i & 1) s += rank[i];
    below += s <= w + 1e-9;
    above += s >= w - 1e-9;
  }
  return std::min(1.0, 2 * std::min(below, above) / (1 << n));
}

TEST(PairedTests, WilcoxonExactKnownValues) {
  // Five positive differences: W+ = 15, the largest of 32 equally likely sums: p = 2/32.
  SignedRank r = wilcoxon_signed_rank({6, 7, 8, 9, 10}, {5, 5, 5, 5, 5});
  EXPECT_EQ(r.n, 5);
  EXPECT_DOUBLE_EQ(r.w_plus, 15);
  EXPECT_DOUBLE_EQ(r.p, 0.0625);
  // Zeros are dropped; a perfectly balanced sample has p = 1.
  r = wilcoxon_signed_rank({1, 2, 3, 3}, {2, 1, 3, 3});
  EXPECT_EQ(r.n, 2);
  EXPECT_DOUBLE_EQ(r.w_plus, 1.5);
  EXPECT_DOUBLE_EQ(r.p, 1.0);
  EXPECT_DOUBLE_EQ(wilcoxon_signed_rank({1, 1}, {1, 1}).p, 1.0);
}

TEST(PairedTests, WilcoxonMatchesEnumerationWithTies) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> step(-4, 4);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 14;
    std::vector<double> a(n), b(n, 0.0), d(n);
    for (int i = 0; i < n; ++i) d[i] = a[i] = step(rng);  // many ties and zeros
    const SignedRank r = wilcoxon_signed_rank(a, b);
    EXPECT_TRUE(r.exact);
    EXPECT_NEAR(r.p, brute_force_p(d), 1e-12) << "trial " << trial;
  }
}

TEST(PairedTests, WilcoxonNormalApproximationBeyond200Pairs) {
  std::vector<double> a, b;
  for (int i = 0; i < 300; ++i) a.push_back(i % 7 - 2.9), b.push_back(0);
  const SignedRank r = wilcoxon_signed_rank(a, b);
  EXPECT_FALSE(r.exact);
  EXPECT_GT(r.p, 0);
  EXPECT_LT(r.p, 1);
}

const char* kHeader =
    "controller,task,magnitude,depth,sigma_px,trial,seed,outcome,iterations,final_error_px,wall_us\n";

EpisodeTable table(const std::string& body, const std::string& name) {
  EpisodeTable t;
  std::string err;
  EXPECT_TRUE(parse_episode_table(kHeader + body, name, &t, &err)) << err;
  return t;
}

TEST(PairedComparison, PairsByCellAndTrial) {
  const EpisodeTable t = table(
      "x,oar,30,true,0.5,0,11,converged,40,0.5,9\n"
      "x,oar,30,true,0.5,1,12,converged,42,0.6,9\n"
      "x,oar,30,true,0.5,2,13,timeout,300,9,9\n"
      "y,oar,30,true,0.5,2,13,converged,50,0.7,1\n"   // written in another order
      "y,oar,30,true,0.5,0,11,retreat,20,40,1\n"
      "y,oar,30,true,0.5,1,12,converged,45,0.9,1\n",
      "t.csv");
  Comparison c;
  std::string err;
  ASSERT_TRUE(compare_controllers(t, "x", t, "y", &c, &err)) << err;
  ASSERT_EQ(c.cells.size(), 1u);
  const CellComparison& x = c.cells[0];
  EXPECT_EQ(x.n, 3);
  EXPECT_DOUBLE_EQ(x.success_a, 2.0 / 3);
  EXPECT_DOUBLE_EQ(x.success_b, 2.0 / 3);
  EXPECT_EQ(x.a_only, 1);  // trial 0
  EXPECT_EQ(x.b_only, 1);  // trial 2
  EXPECT_DOUBLE_EQ(x.mcnemar_p, 1.0);
  ASSERT_EQ(x.metrics[0].metric, "iterations");
  EXPECT_DOUBLE_EQ(x.metrics[0].mean_a, (40 + 42 + 300) / 3.0);
  EXPECT_DOUBLE_EQ(x.metrics[0].mean_b, (20 + 45 + 50) / 3.0);
  // B - A per trial: -20, +3, -250: ranks 2, 1, 3; W+ = 1.
  EXPECT_DOUBLE_EQ(x.iterations_test.w_plus, 1);
  EXPECT_DOUBLE_EQ(x.iterations_test.p, 0.5);
  ASSERT_EQ(x.metrics.size(), 2u);  // wall_us is no metric
  EXPECT_EQ(x.metrics[1].metric, "final_error_px");
}

// A grid value written as 0.3 (a spec's list) and computed as 0.1 * 3 (a {from, to, step}
// range, written 0.30000000000000004) is one cell: the tables pair by value
// (geometry/grid_value.h), for the magnitude and for sigma_px; 0.3001 is another cell.
TEST(PairedComparison, AGridValueWrittenOrComputedIsOneCell) {
  const EpisodeTable a = table("x,oat,0.3,true,0.3,0,11,converged,40,0.5,9\n"
                               "x,oat,0.3,true,0.3,1,12,converged,41,0.5,9\n", "a.csv");
  const EpisodeTable b = table("y,oat,0.30000000000000004,true,0.30000000000000004,1,12,"
                               "converged,50,0.5,9\n"
                               "y,oat,0.30000000000000004,true,0.30000000000000004,0,11,"
                               "timeout,300,9,9\n", "b.csv");
  Comparison c;
  std::string err;
  ASSERT_TRUE(compare_controllers(a, "x", b, "y", &c, &err)) << err;
  ASSERT_EQ(c.cells.size(), 1u);
  EXPECT_EQ(c.cells[0].n, 2);
  EXPECT_DOUBLE_EQ(c.cells[0].metrics[0].mean_a, 40.5);
  EXPECT_DOUBLE_EQ(c.cells[0].metrics[0].mean_b, 175);
  EXPECT_EQ(c.cells[0].a_only, 1);  // trial 0, paired with b's trial 0
  const EpisodeTable other = table("y,oat,0.3001,true,0.3,0,11,converged,40,0.5,9\n"
                                   "y,oat,0.3001,true,0.3,1,12,converged,41,0.5,9\n", "o.csv");
  EXPECT_FALSE(compare_controllers(a, "x", other, "y", &c, &err));
  EXPECT_NE(err.find("the grids differ"), std::string::npos) << err;
}

TEST(PairedComparison, RefusesGridsThatDoNotPair) {
  const EpisodeTable a = table("x,oar,30,true,0,0,11,converged,40,0.5,9\n"
                               "x,oar,60,true,0,0,12,converged,40,0.5,9\n", "a.csv");
  const EpisodeTable b = table("x,oar,30,true,0,0,11,converged,40,0.5,9\n", "b.csv");
  const EpisodeTable s = table("x,oar,30,true,0,0,99,converged,40,0.5,9\n"
                               "x,oar,60,true,0,0,12,converged,40,0.5,9\n", "s.csv");
  Comparison c;
  std::string err;
  EXPECT_FALSE(compare_controllers(a, "x", b, "x", &c, &err));
  EXPECT_EQ(err, "the grids differ: a.csv (x) has oar magnitude 60, depth true, sigma_px 0, "
                 "trial 0, b.csv (x) has not (2 vs 1 episodes)");
  EXPECT_FALSE(compare_controllers(a, "x", s, "x", &c, &err));
  EXPECT_EQ(err, "the seeds differ at oar magnitude 30, depth true, sigma_px 0, trial 0 (11 vs "
                 "99): not the same noise draws");
  EXPECT_FALSE(compare_controllers(a, "x", a, "z", &c, &err));
  EXPECT_EQ(err, "a.csv: no controller 'z' (it has: x)");
  EpisodeTable bad;
  EXPECT_FALSE(parse_episode_table("a,b\n1,2\n", "bad.csv", &bad, &err));
  EXPECT_EQ(err, "bad.csv:1: no column 'controller' (not an episodes.csv)");
  // Every comparison reads iterations (its first metric, the paired test's data).
  EXPECT_FALSE(parse_episode_table(
      "controller,task,magnitude,depth,sigma_px,trial,seed,outcome,final_error_px\n"
      "x,oar,30,true,0,0,11,converged,0.5\n",
      "no_iterations.csv", &bad, &err));
  EXPECT_EQ(err, "no_iterations.csv:1: no column 'iterations' (not an episodes.csv)");
}

}  // namespace
}  // namespace vs
