#pragma once
/// Does the calibrated set agree with the measurements within a stated tolerance (issue 16)?
///
/// A residual that is not significant is not agreement: with three specimens of a noisy test the
/// check cannot see even a large one (a 30 deg AoR error came out p = 0.03). Each observable
/// agrees when the (1 - 2 alpha) interval of its residual lies inside +- its tolerance, the two
/// one-sided tests of equivalence at alpha (Schuirmann, J. Pharmacokinet. Biopharm. 15, 1987); a
/// test agrees when all its levels do, fails when the residual check fails it, and is otherwise
/// undetermined: the data neither confirm nor refute it.

#include <string>
#include <vector>

#include "doe/residual_check.hpp"

namespace soilcal::doe {

enum class Agreement { agrees, undetermined, fails };
const char* to_string(Agreement a);

struct ObservableAgreement {
  std::string test;
  double normal_stress_kPa = 0;
  double low = 0, high = 0;   ///< the residual's (1 - 2 alpha) interval
  double standard_error = 0;  ///< the residual's
  double tolerance = 0;       ///< +- this, in the observable's unit
  bool within = false;        ///< the interval lies inside +- tolerance
  /// The residual's standard error at which the interval would fit inside the tolerance, at this
  /// residual and df; 0 when the residual itself is at or beyond the tolerance.
  double standard_error_needed = 0;
};

struct TestAgreement {
  std::string test;
  Agreement verdict = Agreement::undetermined;
};

struct AgreementCheck {
  std::vector<ObservableAgreement> observables;  ///< the residual check's order
  std::vector<TestAgreement> tests;              ///< the residual check's order
  Agreement verdict = Agreement::undetermined;   ///< fails if any test does, agrees if all do
  double alpha = 0.05;
};

/// `tolerances[i]` (> 0) belongs to `check.observables[i]`. Throws std::invalid_argument naming
/// the index for a size mismatch or a tolerance that is not finite and > 0.
AgreementCheck check_agreement(const ResidualCheck& check, const std::vector<double>& tolerances);

}  // namespace soilcal::doe
