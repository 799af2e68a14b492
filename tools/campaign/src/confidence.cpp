#include "boomgov/campaign/confidence.hpp"

#include <cmath>

namespace boomgov::campaign {
namespace {

// P(X <= k) for X ~ Binomial(n, p), summed in log space so that n of 10^7 does not underflow.
double binomial_cdf(long long k, long long n, double p) {
  if (p <= 0.0) return 1.0;
  if (p >= 1.0) return k >= n ? 1.0 : 0.0;
  const double log_p = std::log(p), log_q = std::log1p(-p);
  const double log_n_factorial = std::lgamma(static_cast<double>(n) + 1.0);
  double sum = 0.0;
  for (long long i = 0; i <= k; ++i) {
    const double di = static_cast<double>(i), dn = static_cast<double>(n);
    const double log_term = log_n_factorial - std::lgamma(di + 1.0) - std::lgamma(dn - di + 1.0) + di * log_p + (dn - di) * log_q;
    sum += std::exp(log_term);
  }
  return sum;
}

}  // namespace

double binomial_upper_bound(long long failures, long long trials, double confidence) {
  if (trials <= 0) return 1.0;
  if (failures >= trials) return 1.0;
  const double alpha = 1.0 - confidence;
  if (failures == 0) return -std::expm1(std::log(alpha) / static_cast<double>(trials));  // closed form
  // The CDF falls monotonically in p: bisect for CDF = alpha.
  double lo = static_cast<double>(failures) / static_cast<double>(trials), hi = 1.0;
  for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (binomial_cdf(failures, trials, mid) > alpha ? lo : hi) = mid;
  }
  return hi;
}

}  // namespace boomgov::campaign
