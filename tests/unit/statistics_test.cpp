// The statistics of a paired verdict (compare/paired_tests.h): Wilson's interval, the paired
// difference of proportions (Newcombe), the median paired difference with the sign test's
// interval, the smallest p a number of pairs can give, and Holm's adjustment. Each is checked
// against its definition (first principles) and against values computed elsewhere: by hand, or
// by scipy 1.17.1 once (the commands are given beside the numbers).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "compare/paired_tests.h"

namespace vs {
namespace {

// Wilson's bounds are where the score test is exactly at z: |p - p0| = z sqrt(p0 (1 - p0) / n).
TEST(Wilson, BoundsAreWhereTheScoreTestReachesZ) {
  for (int n : {1, 3, 10, 37, 100, 370, 3700})
    for (int k = 0; k <= n; k += std::max(1, n / 7)) {
      const Interval ci = wilson_interval(k, n);
      ASSERT_TRUE(ci.defined);
      const double p = static_cast<double>(k) / n;
      EXPECT_LE(ci.lo, p);
      EXPECT_GE(ci.hi, p);
      for (double p0 : {ci.lo, ci.hi}) {
        if (p0 == p) continue;  // the bound at 0 or n successes is the proportion itself
        const double score = std::abs(p - p0) / std::sqrt(p0 * (1 - p0) / n);
        EXPECT_NEAR(score, kZ95, 1e-9) << k << "/" << n << " at " << p0;
      }
    }
  EXPECT_FALSE(wilson_interval(0, 0).defined);
  EXPECT_THROW(wilson_interval(3, 2), std::invalid_argument);
}

// scipy 1.17.1: scipy.stats.binomtest(k, n).proportion_ci(0.95, method="wilson").
TEST(Wilson, MatchesScipy) {
  struct Case { int k, n; double lo, hi; };
  const Case cases[] = {
      {0, 10, 0.0, 0.27753279986288926},
      {7, 10, 0.39677814746114526, 0.892208732593699},
      {10, 10, 0.7224672001371109, 1.0},
      {95, 100, 0.8882495307680809, 0.978456320845632},
      {1, 37, 0.004786974451940429, 0.13824069863730515},
      {185, 370, 0.44931559366462004, 0.55068440633538},
  };
  for (const Case& c : cases) {
    const Interval ci = wilson_interval(c.k, c.n);
    EXPECT_NEAR(ci.lo, c.lo, 1e-12) << c.k << "/" << c.n;
    EXPECT_NEAR(ci.hi, c.hi, 1e-12) << c.k << "/" << c.n;
  }
}

// scipy 1.17.1: binomtest(b, b + c, 0.5).pvalue (McNemar's exact test is that binomial test)
// and wilcoxon(d, method="exact").pvalue, beside the hand-made cases of compare_test.cpp.
TEST(PairedTests, MatchScipy) {
  EXPECT_NEAR(mcnemar_exact_p(3, 12), 0.03515625, 1e-15);
  EXPECT_NEAR(mcnemar_exact_p(20, 45), 0.0026263768106840374, 1e-15);
  const std::vector<double> d = {6, 7, 8, 9, 10, 3, -2, 5, 1, 4};
  EXPECT_NEAR(wilcoxon_signed_rank(d, std::vector<double>(d.size(), 0.0)).p, 0.005859375, 1e-15);
}

// The paired difference: its point value is (A only - B only) / n; the interval holds it, lies
// in [-1, 1], mirrors when the laws swap, and with phi = 0 (a constant margin) it is the
// square-and-add combination of the two Wilson intervals (Newcombe's method 10).
TEST(PairedProportionDifference, FirstPrinciples) {
  const PairedCounts c{36, 12, 2, 0};
  const ProportionDifference a = paired_proportion_difference(c);
  EXPECT_DOUBLE_EQ(a.difference, 10.0 / 50);
  EXPECT_TRUE(a.ci95.defined);
  EXPECT_LT(a.ci95.lo, a.difference);
  EXPECT_GT(a.ci95.hi, a.difference);
  // A negative correlation of the pairs (phi < 0: here A fails only where B succeeds) widens
  // the interval beyond the one of independent samples (phi = 0).
  const double w1 = a.difference - a.ci95.lo;
  const Interval ia = wilson_interval(48, 50), ib = wilson_interval(38, 50);
  EXPECT_GT(w1, std::hypot(48.0 / 50 - ia.lo, ib.hi - 38.0 / 50));
  // Swapping the laws mirrors the interval.
  const ProportionDifference m = paired_proportion_difference({36, 2, 12, 0});
  EXPECT_DOUBLE_EQ(m.difference, -a.difference);
  EXPECT_NEAR(m.ci95.lo, -a.ci95.hi, 1e-12);
  EXPECT_NEAR(m.ci95.hi, -a.ci95.lo, 1e-12);
  // Both always succeed (the margins are constant, phi = 0): the interval is
  // [-(1 - lo), 1 - lo] with lo the Wilson lower bound of n/n.
  const ProportionDifference same = paired_proportion_difference({10, 0, 0, 0});
  const double w = 1 - wilson_interval(10, 10).lo;
  EXPECT_EQ(same.difference, 0);
  EXPECT_NEAR(same.ci95.lo, -w, 1e-12);
  EXPECT_NEAR(same.ci95.hi, w, 1e-12);
  // A wins every pair: the difference is 1, the upper bound 1, the lower 1 - sqrt(2) (1 - lo)
  // with lo the Wilson lower bound of 20/20 (= 1 minus the upper bound of 0/20; phi = 0).
  const ProportionDifference all = paired_proportion_difference({0, 20, 0, 0});
  EXPECT_EQ(all.difference, 1);
  EXPECT_EQ(all.ci95.hi, 1);
  EXPECT_NEAR(all.ci95.lo, 1 - std::sqrt(2.0) * (1 - wilson_interval(20, 20).lo), 1e-12);
  EXPECT_NEAR(1 - wilson_interval(20, 20).lo, wilson_interval(0, 20).hi, 1e-12);
  EXPECT_FALSE(paired_proportion_difference({}).ci95.defined);
}

// By hand: n = 10, P(X <= 1) = 11/1024 <= 0.025 < P(X <= 2) = 56/1024, so the interval is
// [d_(2), d_(9)]; n = 6: P(X <= 0) = 1/64 <= 0.025, [d_(1), d_(6)]; n = 5: 1/32 > 0.025, none.
TEST(MedianDifference, SignTestIntervalByHand) {
  const MedianDifference m = median_difference({5, -3, 8, 1, 0, 2, 9, -1, 4, 7});
  EXPECT_EQ(m.n, 10);
  EXPECT_EQ(m.median, 3);  // sorted -3 -1 0 1 2 4 5 7 8 9: (2 + 4) / 2
  ASSERT_TRUE(m.ci95.defined);
  EXPECT_EQ(m.ci95.lo, -1);
  EXPECT_EQ(m.ci95.hi, 8);
  const MedianDifference six = median_difference({3, 1, 2, 6, 5, 4});
  ASSERT_TRUE(six.ci95.defined);
  EXPECT_EQ(six.ci95.lo, 1);
  EXPECT_EQ(six.ci95.hi, 6);
  EXPECT_EQ(six.median, 3.5);
  const MedianDifference five = median_difference({1, 2, 3, 4, 5});
  EXPECT_FALSE(five.ci95.defined);
  EXPECT_EQ(five.median, 3);
  EXPECT_EQ(median_difference({}).n, 0);
  // Large n (log-space pmf): the interval's ranks are those of the normal approximation
  // n/2 -/+ 1.96 sqrt(n)/2 to within one, and it covers the median of 0..n-1.
  std::vector<double> big(3700);
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<double>(i);
  const MedianDifference b = median_difference(big);
  ASSERT_TRUE(b.ci95.defined);
  EXPECT_NEAR(b.ci95.lo, 1850 - 0.5 * kZ95 * std::sqrt(3700.0), 2);
  EXPECT_NEAR(b.ci95.hi, 1849 + 0.5 * kZ95 * std::sqrt(3700.0), 2);
}

TEST(SmallestPairedP, ReachesFivePercentFromSixPairs) {
  EXPECT_EQ(smallest_paired_p(0), 1);
  EXPECT_EQ(smallest_paired_p(1), 1);
  EXPECT_EQ(smallest_paired_p(5), 1.0 / 16);
  EXPECT_EQ(smallest_paired_p(6), 1.0 / 32);
  // The smallest McNemar p of n discordant pairs is that of n to 0.
  for (int n = 1; n < 12; ++n) EXPECT_DOUBLE_EQ(smallest_paired_p(n), mcnemar_exact_p(0, n)) << n;
}

// By hand: p = (0.01, 0.04, 0.03, 0.005): sorted 0.005, 0.01, 0.03, 0.04 times 4, 3, 2, 1 is
// 0.02, 0.03, 0.06, 0.04, made non-decreasing 0.02, 0.03, 0.06, 0.06; back in the given order.
TEST(Holm, ByHand) {
  const std::vector<double> adj = holm_adjust({0.01, 0.04, 0.03, 0.005});
  ASSERT_EQ(adj.size(), 4u);
  EXPECT_DOUBLE_EQ(adj[0], 0.03);
  EXPECT_DOUBLE_EQ(adj[1], 0.06);
  EXPECT_DOUBLE_EQ(adj[2], 0.06);
  EXPECT_DOUBLE_EQ(adj[3], 0.02);
  EXPECT_EQ(holm_adjust({0.5, 0.9}), (std::vector<double>{1.0, 1.0}));  // capped at 1
  EXPECT_TRUE(holm_adjust({}).empty());
  // One p-value: unchanged. Never below the raw p.
  EXPECT_EQ(holm_adjust({0.012}), std::vector<double>{0.012});
  const std::vector<double> raw = {0.2, 0.001, 0.04, 0.04, 0.7};
  const std::vector<double> h = holm_adjust(raw);
  for (std::size_t i = 0; i < raw.size(); ++i) EXPECT_GE(h[i], raw[i]);
  EXPECT_EQ(h[2], h[3]);  // ties stay tied
}

}  // namespace
}  // namespace vs
