#include "compare/paired_tests.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace vs {

double mcnemar_exact_p(int b, int c) {
  if (b < 0 || c < 0) throw std::invalid_argument("mcnemar_exact_p: negative count");
  const int n = b + c;
  if (n == 0) return 1.0;
  const int k = std::min(b, c);
  // P(X <= k) for X ~ Binomial(n, 1/2): C(n, i) 2^-n by the recurrence (exact in doubles for
  // the trial counts of a grid cell), in log space once 2^-n would underflow.
  double cdf = 0;
  if (n <= 1000) {
    double pmf = std::ldexp(1.0, -n);
    for (int i = 0; i <= k; ++i) {
      cdf += pmf;
      pmf = pmf * (n - i) / (i + 1);
    }
  } else {
    for (int i = 0; i <= k; ++i)
      cdf += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) -
                      n * std::log(2.0));
  }
  return std::min(1.0, 2.0 * cdf);
}

SignedRank wilcoxon_signed_rank(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) throw std::invalid_argument("wilcoxon_signed_rank: unpaired samples");
  std::vector<double> d;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i] - b[i] != 0) d.push_back(a[i] - b[i]);
  SignedRank r;
  r.n = static_cast<int>(d.size());
  if (r.n == 0) return r;

  // Mean ranks of |d|; doubled so that tied ranks (halves) are integers.
  std::vector<std::size_t> order(d.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t i, std::size_t j) { return std::abs(d[i]) < std::abs(d[j]); });
  std::vector<int> rank2(d.size());
  double tie_term = 0;  // sum of t^3 - t over groups of ties
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && std::abs(d[order[j + 1]]) == std::abs(d[order[i]])) ++j;
    const int doubled = static_cast<int>(i + j + 2);  // 2 * mean of ranks i+1 .. j+1
    for (std::size_t k = i; k <= j; ++k) rank2[order[k]] = doubled;
    const double t = static_cast<double>(j - i + 1);
    tie_term += t * t * t - t;
    i = j + 1;
  }
  int w2 = 0;  // doubled W+
  for (std::size_t i = 0; i < d.size(); ++i)
    if (d[i] > 0) w2 += rank2[i];
  r.w_plus = w2 / 2.0;

  const double n = r.n;
  if (r.n <= 200) {
    // Under the null each rank's sign is + or - with probability 1/2, independently: count
    // the sign assignments by their doubled rank sum.
    const int total2 = std::accumulate(rank2.begin(), rank2.end(), 0);
    std::vector<double> count(total2 + 1, 0.0);
    count[0] = 1;
    int reach = 0;
    for (int rk : rank2) {
      for (int s = reach; s >= 0; --s)
        if (count[s] != 0) count[s + rk] += count[s];
      reach += rk;
    }
    double below = 0, above = 0, all = 0;
    for (int s = 0; s <= total2; ++s) {
      all += count[s];
      if (s <= w2) below += count[s];
      if (s >= w2) above += count[s];
    }
    r.p = std::min(1.0, 2.0 * std::min(below, above) / all);
    r.exact = true;
    return r;
  }
  const double mean = n * (n + 1) / 4;
  const double var = n * (n + 1) * (2 * n + 1) / 24 - tie_term / 48;
  const double z = (r.w_plus - mean) / std::sqrt(var);
  r.p = std::min(1.0, std::erfc(std::abs(z) / std::sqrt(2.0)));
  r.exact = false;
  return r;
}

Interval wilson_interval(int successes, int n, double z) {
  if (n < 0 || successes < 0 || successes > n)
    throw std::invalid_argument("wilson_interval: counts out of range");
  Interval r;
  if (n == 0) return r;
  const double p = static_cast<double>(successes) / n, z2 = z * z;
  const double centre = (p + z2 / (2.0 * n)) / (1 + z2 / n);
  const double half = z / (1 + z2 / n) * std::sqrt(p * (1 - p) / n + z2 / (4.0 * n * n));
  // At 0 and n successes one bound is the proportion itself (the rounding of centre -/+ half).
  r.lo = successes == 0 ? 0.0 : std::max(0.0, centre - half);
  r.hi = successes == n ? 1.0 : std::min(1.0, centre + half);
  r.defined = true;
  return r;
}

ProportionDifference paired_proportion_difference(const PairedCounts& c, double z) {
  ProportionDifference r;
  const int n = c.n();
  if (n == 0) return r;
  const int a_succ = c.both + c.a_only, b_succ = c.both + c.b_only;
  const double pa = static_cast<double>(a_succ) / n, pb = static_cast<double>(b_succ) / n;
  r.difference = pa - pb;
  const Interval ia = wilson_interval(a_succ, n, z), ib = wilson_interval(b_succ, n, z);
  // phi: the correlation of the two successes over the pairs (0 when a margin is constant).
  const double margins = static_cast<double>(a_succ) * (n - a_succ) * b_succ * (n - b_succ);
  const double phi =
      margins > 0 ? (static_cast<double>(c.both) * c.neither -
                     static_cast<double>(c.a_only) * c.b_only) / std::sqrt(margins)
                  : 0.0;
  const double la = pa - ia.lo, ua = ia.hi - pa, lb = pb - ib.lo, ub = ib.hi - pb;
  const double below = std::sqrt(std::max(0.0, la * la - 2 * phi * la * ub + ub * ub));
  const double above = std::sqrt(std::max(0.0, ua * ua - 2 * phi * ua * lb + lb * lb));
  r.ci95 = {std::max(-1.0, r.difference - below), std::min(1.0, r.difference + above), true};
  return r;
}

MedianDifference median_difference(std::vector<double> d) {
  MedianDifference r;
  r.n = static_cast<int>(d.size());
  if (d.empty()) return r;
  std::sort(d.begin(), d.end());
  const std::size_t n = d.size();
  r.median = n % 2 ? d[n / 2] : 0.5 * (d[n / 2 - 1] + d[n / 2]);
  // The largest j with P(X <= j) <= 0.025, X ~ Binomial(n, 1/2), by the pmf's recurrence.
  double cdf = 0;
  int j = -1;
  if (n <= 1000) {
    double pmf = std::ldexp(1.0, -static_cast<int>(n));
    for (std::size_t i = 0; i < n; ++i) {
      cdf += pmf;
      if (cdf > 0.025) break;
      j = static_cast<int>(i);
      pmf = pmf * static_cast<double>(n - i) / static_cast<double>(i + 1);
    }
  } else {  // 2^-n underflows: the pmf in log space
    const double nn = static_cast<double>(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double ii = static_cast<double>(i);
      cdf += std::exp(std::lgamma(nn + 1) - std::lgamma(ii + 1) - std::lgamma(nn - ii + 1) -
                      nn * std::log(2.0));
      if (cdf > 0.025) break;
      j = static_cast<int>(i);
    }
  }
  if (j < 0) return r;  // fewer than 6 pairs: no interval at 95 %
  const std::size_t k = static_cast<std::size_t>(j) + 1;  // 1-based rank of the lower bound
  r.ci95 = {d[k - 1], d[n - k], true};
  return r;
}

double smallest_paired_p(int n) { return n <= 0 ? 1.0 : std::min(1.0, std::ldexp(1.0, 1 - n)); }

std::vector<double> holm_adjust(const std::vector<double>& p) {
  const std::size_t m = p.size();
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return p[i] < p[j]; });
  std::vector<double> adjusted(m);
  double running = 0;
  for (std::size_t i = 0; i < m; ++i) {
    running = std::max(running, std::min(1.0, static_cast<double>(m - i) * p[order[i]]));
    adjusted[order[i]] = running;
  }
  return adjusted;
}

}  // namespace vs
