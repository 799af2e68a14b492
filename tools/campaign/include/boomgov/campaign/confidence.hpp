#pragma once
// How far a campaign's count of violating maneuvers bounds the violation rate: the exact
// (Clopper-Pearson) one-sided upper confidence bound of a binomial proportion.

namespace boomgov::campaign {

// The largest rate p for which seeing `failures` or fewer in `trials` independent trials still
// has probability >= 1 - confidence: P(X <= failures; trials, p) = 1 - confidence. With no
// failure this is 1 - (1 - confidence)^(1/trials), about 3/trials at 95 % (the rule of three).
// 1 when trials is 0. Requires 0 <= failures <= trials and 0 < confidence < 1.
double binomial_upper_bound(long long failures, long long trials, double confidence = 0.95);

}  // namespace boomgov::campaign
