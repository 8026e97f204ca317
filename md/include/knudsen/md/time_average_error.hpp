#pragma once
// The standard error of a time average from its series of block values, by a model of how the
// variance of block means changes with block length (the blocking curve).
//
// Why a model. Between thermal walls the block values of one strip are correlated over the
// slowest relaxation of the system, heat diffusing across L: a few hundred collisions per
// particle. Temperatures and densities are positively correlated over that time, so plain block
// averaging on blocks shorter than it reports errors too small. Heat fluxes are anti-correlated:
// the energy held between a strip and a wall is bounded, so a block that carried more heat than
// average is followed by blocks that carry less (q_block = w_block − ΔE_block/t with ΔE bounded),
// and block averaging reports errors too large — by a factor 2–2.6 at the paper's lengths (the
// seed-scatter test of docs/accuracy-vs-time.md). Taking the largest error over blocking levels
// (Flyvbjerg & Petersen) repairs neither: it keeps the anti-correlated errors too large, and on a
// short run the levels with long blocks have too few groups for their own bias to vanish.
//
// The model. The values x_b of n consecutive blocks (one unit of time each) are a stationary
// process whose sum over a duration t has variance
//
//     F(t) = c t + a φ(t),   φ(t) = 2τ² (t/τ − 1 + e^{−t/τ}),
//
// white noise of strength c plus one exponentially correlated part of amplitude a and correlation
// time τ (a < 0: anti-correlated). The variance of the mean of the whole run is F(n)/n². At a
// blocking level of g groups of length t = n/g, the observed o_g = s²(group means)/g has the
// expected value
//
//     E[o_g] = [F(t)/t² − F(n)/n²] / (g − 1),
//
// exactly, including the bias of the sample variance when groups are correlated (it comes from
// Var(group mean) and Var(grand mean) alone). o_g (g − 1)/E[o_g] is taken as χ² with g − 1
// degrees of freedom at every level (a pseudo-likelihood: the levels are nested, not
// independent), and (c, a, τ) are found by maximum likelihood: (c, a) enter E linearly (a
// weighted least-squares solve, reweighted with the model's own E), τ by a one-dimensional search
// of the likelihood over ln τ. Several series of one quantity (the strips of a profile) share τ,
// the system's relaxation time, and each has its own c and a.
//
// Limits. τ is searched in [0.5, n/8] blocks: a correlation time longer than an eighth of the run
// cannot be measured from it, and an estimate at the bound is flagged (the run is too short for
// its own error bars; combine seeds). One exponential is a model: tested against independent seeds
// on the paper's scenes from 2,000 to 32,000 collisions per particle (docs/accuracy-vs-time.md)
// and against processes with known variance (tests/md/test_time_average_error.cpp).

#include <cstddef>
#include <vector>

namespace knudsen::md {

struct TimeAverageErrors {
  std::vector<double> standard_error;  // one per series: √(F(n)/n²)
  double correlation_time = 0.0;       // τ, in blocks, shared by the series
  bool correlated = false;             // the correlated model was chosen (else white noise: a = 0)
  double likelihood_ratio = 0.0;  // 2 (ln L_correlated − ln L_white), the statistic of that choice
  bool at_bound = false;  // τ came out at its upper bound n/8: the run is too short for its errors
};

// `series[s][b]`: block b's value of series s (all of the same length n ≥ 4); their means are
// the estimates. A series with no variance has error 0. `finest_scale` (blocks, rounded down to a
// power of 2, and kept at most n/16): the finest Haar scale the model is fitted to; faster
// fluctuations are taken as part of the block means (md/results.cpp says which scale and why).
TimeAverageErrors time_average_errors(const std::vector<std::vector<double>>& series,
                                      std::size_t finest_scale = 1);

// One series.
double time_average_error(const std::vector<double>& series);

// How many independent measurements the time averages of several series are worth together,
// when their errors are correlated (the strips of one profile: a slow mode of the system moves
// many strips at once; for q, nearly the whole profile). With C the correlation matrix of the
// averages' errors, the sum of k² independent χ²₁ variables weighted by C has the variance of
// tr(C)²/tr(C²) independent ones (Satterthwaite), so that number is returned: the count of the
// series when they are uncorrelated, 1 when they move as one. C is estimated from the means of
// `groups` consecutive groups of blocks (groups longer than the correlation time, so that their
// correlation is that of the whole run's averages), each off-diagonal C_ij² less its sampling bias
// (1 − C_ij²)²/(groups − 1) (E[r²] = 1/(groups − 1) for uncorrelated normal pairs), the result
// kept within [1, count]. Series with no variance are left out (0 when none varies). Returns the
// count of series when there are fewer than 2·groups blocks.
double independent_count(const std::vector<std::vector<double>>& series, std::size_t groups = 16);

}  // namespace knudsen::md
