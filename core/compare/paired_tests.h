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

}  // namespace vs
