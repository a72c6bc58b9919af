#pragma once
/// Residual diagnosis: which term the model lacks. Each candidate term not in the model (omitted
/// interactions and powers the design can estimate, and columns of the data held out of the
/// model) is tested by its partial F on the residual; the best one is added while significant.

#include <optional>
#include <string>
#include <vector>

#include "doe/least_squares.hpp"

namespace soilcal::doe {

struct DiagnosisOptions {
  double alpha = 0.05;   ///< family-wise significance of one round (Bonferroni over the candidates)
  int max_order = 3;     ///< candidates up to this total degree (3: A^2*B, A*B*C, ...)
  int max_added = 5;     ///< rounds at most (each adds one term while significant)
  int min_df_residual = 2;  ///< a candidate must leave this many residual degrees of freedom
};

struct CandidateTest {
  std::string term;
  double F = 0, p = 1, p_adjusted = 1;
  /// Candidates this design cannot tell apart from `term` given the model (their columns agree
  /// once the model's columns are projected out): in a Box-Behnken design A^2*B and B*C^2 are one
  /// such pair. The representative is the term with fewest held-out columns, then lowest order.
  std::vector<std::string> aliases{};
};

struct DiagnosisRound {
  std::vector<CandidateTest> candidates;  ///< every estimable candidate, largest F first
  std::optional<std::string> added;       ///< the term added this round, if significant
};

struct ModelQuality {
  double rmse = 0;  ///< sqrt(RSS / n)
  std::optional<double> press, lack_of_fit_p;
};

struct Diagnosis {
  std::vector<DiagnosisRound> rounds;
  std::vector<std::string> added_terms;
  ModelQuality before, after;
  std::vector<Term> terms;  ///< the final model
};

/// `terms` are over all columns of `data`; columns no model term uses are candidate held-out
/// factors. Throws std::invalid_argument if the model cannot be fitted.
Diagnosis diagnose_terms(const Dataset& data, const std::vector<Term>& terms, const DiagnosisOptions& options = {});

}  // namespace soilcal::doe
