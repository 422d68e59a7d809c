// Paired tests for two control laws run on the same episodes (same grid cell, trial and seed,
// so the same noise draws): McNemar's test on success and the Wilcoxon signed-rank test on a
// per-episode number (iterations). Exact where the sample is small enough to enumerate, which
// is every cell of the paper's grids (100 trials).
#pragma once

#include <vector>

namespace vs {

// McNemar's exact test: b episodes where A succeeded and B failed, c the reverse. Under the
// null (either law is as likely to win a discordant pair) b ~ Binomial(b + c, 1/2).
// Two-sided p = min(1, 2 P(X <= min(b, c))); 1 when there is no discordant pair.
double mcnemar_exact_p(int b, int c);

struct SignedRank {
  int n = 0;           // pairs with a non-zero difference (zeros are dropped, Wilcoxon's way)
  double w_plus = 0;   // sum of the ranks of the positive differences (ties: mean ranks)
  double p = 1;        // two-sided p; 1 when n == 0
  bool exact = true;   // false: normal approximation with the tie correction (n > 200)
};

// The Wilcoxon signed-rank test of the differences d_i = a_i - b_i. Exact: the permutation
// distribution of W+ given the (tied) ranks, counted by dynamic programming over the doubled
// ranks; two-sided p = min(1, 2 min(P(W+ <= w), P(W+ >= w))).
SignedRank wilcoxon_signed_rank(const std::vector<double>& a, const std::vector<double>& b);

// A two-sided 95 % interval [lo, hi]; `defined` false when the data cannot give one (no
// episodes, or too few pairs for the order statistics).
struct Interval {
  double lo = 0, hi = 0;
  bool defined = false;
};

// The 1.96 of a two-sided 95 % normal interval (the 0.975 quantile of the standard normal).
constexpr double kZ95 = 1.959963984540054;

// Wilson's score interval for a binomial proportion: the proportions p0 that the score test
// |k/n - p0| / sqrt(p0 (1 - p0) / n) <= z does not reject. Undefined for n == 0.
Interval wilson_interval(int successes, int n, double z = kZ95);

// Paired success of two laws on the same episodes: both succeeded, only A, only B, neither.
struct PairedCounts {
  int both = 0, a_only = 0, b_only = 0, neither = 0;
  int n() const { return both + a_only + b_only + neither; }
};

// The difference of the paired success proportions, p_A - p_B = (a_only - b_only) / n, and
// Newcombe's interval for it (1998, "method 10": each proportion's Wilson interval, combined with
// the correlation of the pairs, phi). Undefined for n == 0.
struct ProportionDifference {
  double difference = 0;
  Interval ci95;
};
ProportionDifference paired_proportion_difference(const PairedCounts& c, double z = kZ95);

// The median of paired differences d_i and the distribution-free interval of the sign test:
// [d_(k), d_(n+1-k)] of the sorted differences, k - 1 the largest j with P(X <= j) <= 2.5 % for
// X ~ Binomial(n, 1/2) (coverage at least 95 %, whatever the distribution and ties). Undefined
// (ci95.defined false) below 6 pairs, where no such k exists; the median is 0 with no pair.
struct MedianDifference {
  int n = 0;
  double median = 0;
  Interval ci95;
};
MedianDifference median_difference(std::vector<double> d);

// The smallest two-sided p-value an exact paired test of n pairs can give (all n differences,
// or discordant pairs, on one side): 2^(1-n), 1 for n == 0. Below 0.05 only from 6 pairs on:
// with fewer, no outcome can reach significance ("too few trials to tell").
double smallest_paired_p(int n);

// Holm's step-down adjustment of a family of p-values, in the order given: sorted ascending,
// the i-th (from 0) is multiplied by (m - i), made non-decreasing, capped at 1. Controls the
// family-wise error rate under any dependence.
std::vector<double> holm_adjust(const std::vector<double>& p);

}  // namespace vs
