#pragma once
/// The error a replicated two-level screening tests its main effects against.
///
/// With replicates the residual of the main-effects model splits into pure error (seed scatter
/// at each point) and lack of fit. When the lack of fit is significant the residual mean square
/// holds the model's misfit as well as the noise: in a Plackett-Burman design the two-factor
/// interactions are partially aliased onto every column, the unused ones included, so a strong
/// factor's interactions inflate the residual and hide every other effect. The pure error is then
/// the model-free estimate of sigma^2 (Montgomery, Design and Analysis of Experiments, 9th ed.,
/// Sec. 6.4 and 8.7); otherwise the residual is, with more degrees of freedom.

#include <optional>
#include <string>
#include <vector>

#include "doe/anova.hpp"

namespace soilcal::doe {

struct ErrorTerm {
  std::string source;  ///< "residual" or "pure_error"
  double sd = 0;       ///< sqrt of its mean square
  int df = 0;
  /// The lack-of-fit test's p (none when the runs are not replicated or the df do not allow it).
  std::optional<double> lack_of_fit_p;
};

/// Pure error when `anova` has a lack-of-fit test with p < alpha, else the residual.
ErrorTerm error_term(const Anova& anova, double alpha);

/// The coefficients of `fit` with standard errors, t, p and 95 % intervals against `error`
/// (se scaled by error.sd / the fit's residual sd; t on error.df). Unchanged when the error is
/// the residual.
std::vector<Coefficient> tested_against(const Fit& fit, const ErrorTerm& error);

}  // namespace soilcal::doe
