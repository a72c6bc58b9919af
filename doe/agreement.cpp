#include "doe/agreement.hpp"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace soilcal::doe {

const char* to_string(Agreement a) {
  switch (a) {
    case Agreement::agrees: return "agrees";
    case Agreement::undetermined: return "undetermined";
    case Agreement::fails: return "fails";
  }
  return "?";
}

namespace {

ObservableAgreement agreement_of(const ObservableResidual& r, double tolerance, double alpha) {
  // one-sided t quantile at alpha: the (1 - 2 alpha) two-sided interval
  const double t = gsl_cdf_tdist_Qinv(alpha, std::max(r.df, 1.0));
  ObservableAgreement a{r.test,
                        r.normal_stress_kPa,
                        r.residual - t * r.standard_error,
                        r.residual + t * r.standard_error,
                        r.standard_error,
                        tolerance};
  a.within = a.low > -tolerance && a.high < tolerance;
  a.standard_error_needed = std::max(0.0, (tolerance - std::abs(r.residual)) / t);
  return a;
}

}  // namespace

AgreementCheck check_agreement(const ResidualCheck& check, const std::vector<double>& tolerances) {
  if (tolerances.size() != check.observables.size())
    throw std::invalid_argument("tolerances: one per observable (" + std::to_string(check.observables.size()) +
                                "), got " + std::to_string(tolerances.size()));
  AgreementCheck out;
  out.alpha = check.alpha;
  for (std::size_t i = 0; i < tolerances.size(); ++i) {
    if (!(std::isfinite(tolerances[i]) && tolerances[i] > 0))
      throw std::invalid_argument("tolerances[" + std::to_string(i) + "] must be finite and > 0");
    out.observables.push_back(agreement_of(check.observables[i], tolerances[i], check.alpha));
  }
  const auto& failed = check.failed_tests;
  for (const TestResidual& t : check.tests) {
    TestAgreement a{t.test, Agreement::agrees};
    if (std::find(failed.begin(), failed.end(), t.test) != failed.end()) a.verdict = Agreement::fails;
    else
      for (const auto& o : out.observables)
        if (o.test == t.test && !o.within) a.verdict = Agreement::undetermined;
    out.tests.push_back(a);
  }
  const auto any = [&](Agreement v) {
    return std::any_of(out.tests.begin(), out.tests.end(), [&](const auto& t) { return t.verdict == v; });
  };
  out.verdict = any(Agreement::fails)          ? Agreement::fails
                : any(Agreement::undetermined) ? Agreement::undetermined
                                               : Agreement::agrees;
  return out;
}

}  // namespace soilcal::doe
