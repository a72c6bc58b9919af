#pragma once
/// Which missing effect does the residual show, and how sure is that (issue 16, items 2-4)?
/// docs/EVIDENCE.md has the model, the thresholds and a worked example.
///
/// Model. For observable i (residual_check.hpp) the residual r_i = measured - simulated mean of
/// the calibrated set. A candidate effect with one parameter theta predicts the change
/// d_i(theta) = s_i(theta) - s_i(base), its signature s simulated at 2-3 values (piecewise linear
/// between them, in log theta if log_scale). Replicate noise model, one for every model compared:
///   (r_i - d_i(theta)) / sigma_i ~ t(nu_i)  (or N(0, 1): ResidualLikelihood::gaussian),
///   sigma_i^2 = sd_m^2/n_m + sd_s^2/n_s + max_c,k var(d_c,i(theta_k)),
/// nu_i the residual's Welch df, the last term the largest signature variance of any candidate at
/// any simulated value (the two means of a difference taken as independent: conservative under
/// common random numbers). Sharing sigma keeps AICc a comparison of fits: a sigma that moved
/// with theta would let a candidate "explain" a residual by claiming more noise. The base model
/// is d = 0 (k = 0), a candidate has k = 1; theta maximises lnL within the simulated range.
/// AICc = -2 lnL + 2k + 2k(k+1)/(n-k-1) (Burnham & Anderson 2002, Sec. 2.4; n = observables);
/// the likelihood ratio 2(lnL - lnL_base) is referred to chi2(1) (Wilks), or to the 50:50
/// mixture of chi2(0) and chi2(1) when the base value is an end of the range (Self & Liang 1987).
/// Explained fraction: 1 - sum((r-d)/sigma)^2 / sum(r/sigma)^2. Intervals: a parametric
/// bootstrap redraws each measured and simulated sample (mean ~ N(mean, sd^2/n), sd^2 ~
/// sd^2 chi2(n-1)/(n-1)) and each signature mean (~ N(mean, se^2)), then refits every candidate.
///
/// Decision: nothing_to_add when the residual is not significant; unexplained when it is but no
/// candidate *explains* it (beats the base model by support_delta_aicc with an explained
/// fraction > 0: the heavy-tailed t alone would let a candidate fit some levels and call the
/// rest outliers) and every candidate is `ruled_out`; undetermined, with the candidates not ruled
/// out as the contenders, when none explains but some signature is too noisy to rule its
/// candidate out; identified when the best explaining candidate is off its bounds, every other
/// explaining one is >= identify_delta_aicc worse, and the bootstrap interval of (best -
/// runner-up) explained fraction excludes 0; otherwise undetermined, naming the contenders and
/// what would separate them.

#include <cstdint>
#include <string>
#include <vector>

#include "doe/evidence_planning.hpp"
#include "doe/residual_check.hpp"
#include "doe/signature_curve.hpp"

namespace soilcal::doe {

struct Interval {
  double low = 0, high = 0;
};

struct CandidateEvidence {
  std::string name, parameter;
  double value = 0, base_value = 0;  ///< maximum-likelihood value within the simulated range
  bool at_bound = false;             ///< value on an end of the range: the data may want beyond it
  double log_likelihood = 0, aicc = 0;
  double delta_aicc = 0;      ///< aicc - the first listed candidate's
  double gain_over_base = 0;  ///< base aicc - aicc (> 0: better than no effect)
  double likelihood_ratio = 0, likelihood_ratio_p = 1;
  double explained_fraction = 0;
  Interval explained_interval, value_interval;  ///< bootstrap percentile intervals
  double selection_frequency = 0;               ///< share of bootstrap replicates in which it has the lowest aicc
  bool explains = false;                        ///< gain_over_base >= support_delta_aicc and explained_fraction > 0
  std::vector<double> predicted_change;         ///< d_i at value, per observable
  SignaturePrecision precision;
  /// The residual left after it is still significant (check_residual) at every value of its
  /// simulated range, its signature's variance there added: it cannot explain the residual even
  /// allowing for its signature's noise.
  bool ruled_out = true;
};

enum class EvidenceOutcome { identified, nothing_to_add, undetermined, unexplained };
const char* to_string(EvidenceOutcome o);

/// The residual's distribution around a model's prediction. student_t: the scaled t with the
/// residual's Welch df, the sampling distribution of a mean whose variance comes from 2-3
/// specimens (a level whose sd happens to come out small cannot dominate); gaussian: sigma known.
enum class ResidualLikelihood { student_t, gaussian };

struct EvidenceOptions {
  ResidualLikelihood likelihood = ResidualLikelihood::student_t;
  double alpha = 0.05;             ///< residual test level
  double support_delta_aicc = 2;   ///< a candidate must beat the base model by this
  double identify_delta_aicc = 6;  ///< and every other candidate by this (evidence ratio e^3 ~ 20)
  int bootstrap_replicates = 200;  ///< 0: no intervals (all 0), the decision rests on AICc alone
  double interval_level = 0.95;
  std::uint64_t seed = 1;        ///< GSL mt19937 seed of the bootstrap
  SeparationOptions separation;  ///< power, extra normal stresses (its alpha is set from alpha)
};

struct EvidenceReport {
  ResidualCheck residual;
  int observations = 0;
  double base_log_likelihood = 0, base_aicc = 0;
  std::vector<CandidateEvidence> candidates;  ///< those that explain first, each group by aicc
  EvidenceOutcome outcome = EvidenceOutcome::nothing_to_add;
  int winner = -1;                      ///< index into candidates when identified
  std::vector<std::string> contenders;  ///< when undetermined
  Interval winner_margin;               ///< bootstrap interval of best - runner-up explained fraction
  std::vector<Separation> separations;  ///< when undetermined: the best against each other contender
  std::string reason;                   ///< one line for people
};

/// AICc of a model with k parameters fitted to n observations (n > k + 1).
double aicc(double log_likelihood, int parameters, int observations);

/// Throws std::invalid_argument naming the field for bad observables (check_residual), fewer
/// than 3 observables, two candidates of one name, a signature whose sizes disagree with the
/// observables (SignatureCurve), bad options, or an extra normal stress outside the measured
/// range of options.separation.shear_test.
EvidenceReport weigh_evidence(const std::vector<Observable>& observables,
                              const std::vector<CandidateSignature>& candidates, const EvidenceOptions& options = {});

}  // namespace soilcal::doe
