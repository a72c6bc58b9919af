#pragma once
/// Power of two-level comparisons: what a design with a given noise can detect, and how many
/// replicates it needs to detect a given effect.
///
/// A main effect of a two-level design (Plackett-Burman, 2^k) is the mean of the N/2 runs at the
/// high level minus the mean of the N/2 at the low level, so its standard error is
/// 2 sigma / sqrt(N). With a two-sided test at level alpha on df residual degrees of freedom, an
/// effect of size delta is detected with probability `power` when
///   delta >= (t_{1-alpha/2, df} + t_{power, df}) * SE
/// (the usual central-t approximation of the noncentral t, e.g. Montgomery, Design and Analysis
/// of Experiments, 9th ed., Sec. 6.6; it reproduces G*Power's n = 64 per group for d = 0.5).

namespace soilcal::doe {

/// Standard error of a two-level main effect from N runs (high and low halves) with noise sigma.
double effect_standard_error(double sigma, int runs);

/// The smallest effect detected with probability `power` at two-sided level `alpha` on `df`
/// degrees of freedom. Throws std::invalid_argument for sigma < 0, runs < 2, df < 1, or alpha,
/// power outside (0, 1).
double minimum_detectable_effect(double sigma, int runs, double df, double alpha = 0.05, double power = 0.8);

/// Replicates of every run of an N-run two-level design (N = base_runs) so that an effect of
/// `delta` is detected with the given power; df of the replicated design is taken as
/// replicates * base_runs - model_terms. Returns the smallest such count, capped at max_replicates
/// (the cap is returned when even it does not reach the power: compare minimum_detectable_effect).
int replicates_for_effect(double sigma, int base_runs, int model_terms, double delta, double alpha = 0.05,
                          double power = 0.8, int max_replicates = 1000);

/// Replicates n of one point so that the standard error of its mean, s / sqrt(n), is at most
/// `standard_error` (at least 2, for a sample sd).
int replicates_for_standard_error(double sd, double standard_error, int max_replicates = 1000);

}  // namespace soilcal::doe
