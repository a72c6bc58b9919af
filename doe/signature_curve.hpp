#pragma once
/// A candidate effect's signature as curves of its parameter: the change of every observable
/// from the base value, and the variance of that change, piecewise linear between the simulated
/// values (GSL linear interpolation; in log(value) when log_scale).

#include <gsl/gsl_interp.h>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace soilcal::doe {

/// One candidate's simulated response on every observable (same order as the observables).
struct CandidateSignature {
  std::string name;            ///< e.g. "bonds"
  std::string parameter;       ///< e.g. "bond_strength_Pa"
  bool log_scale = false;      ///< interpolate in log(value); values > 0 then
  std::vector<double> values;  ///< strictly ascending, >= 2, the base value among them
  std::size_t base_index = 0;
  std::vector<std::vector<double>> mean;            ///< [value][observable] simulated mean
  std::vector<std::vector<double>> standard_error;  ///< [value][observable] of the mean, >= 0
  int seeds = 2;                                    ///< seed replicates behind each mean (for the power calculations)
  /// Optional [value][observable]: SE of mean - mean(base) from seed-paired runs (common random
  /// numbers, much below the two SEs combined). Empty: the two means taken as independent.
  std::vector<std::vector<double>> change_standard_error;
};

/// A signature from the runs: replicates[value][observable] holds the seed replicates of one
/// mean. SE = sd / sqrt(n); a mean from one seed takes fallback_seed_sd[observable] / 1 (e.g. the
/// calibrated set's seed sd there: the seed scatter hardly changes with the parameter). seeds is
/// the smallest replicate count. seed_paired: replicate j of every value ran with the base
/// value's seed j, so change_standard_error is the sd of the paired differences / sqrt(n) (where
/// both have the same n >= 2; elsewhere the independent combination). Throws
/// std::invalid_argument naming the field for sizes that disagree, an empty replicate list, or a
/// one-seed mean without a fallback > 0.
CandidateSignature signature_from_replicates(std::string name, std::string parameter, bool log_scale,
                                             std::vector<double> values, std::size_t base_index,
                                             const std::vector<std::vector<std::vector<double>>>& replicates,
                                             const std::vector<double>& fallback_seed_sd = {},
                                             bool seed_paired = false);

class SignatureCurve {
 public:
  /// Throws std::invalid_argument naming the signature and field when its sizes disagree with
  /// `observables`, values are not strictly ascending, base_index is out of range, a standard
  /// error is negative or not finite, a log-scale value is not positive, or seeds < 1.
  SignatureCurve(const CandidateSignature& s, std::size_t observables);

  double lo() const { return xs_.front(); }  ///< ends of the simulated range, on the axis
  double hi() const { return xs_.back(); }
  double base_axis() const { return xs_[base_]; }
  double to_axis(double value) const;
  double from_axis(double x) const;
  std::size_t observables() const { return change_.size(); }
  int seeds() const { return seeds_; }

  /// d_i(x) = s_i(x) - s_i(base); x is clamped to [lo, hi].
  double change(std::size_t i, double x) const;
  /// Variance of d_i(x): change_standard_error^2 when given, else se(x)^2 + se(base)^2 (the two
  /// means independent: conservative under common random numbers), 0 at the base; interpolated.
  double variance(std::size_t i, double x) const;
  /// The largest variance of d_i over the simulated values.
  double max_variance(std::size_t i) const;

 private:
  struct InterpFree {
    void operator()(gsl_interp* p) const { gsl_interp_free(p); }
  };
  using Interp = std::unique_ptr<gsl_interp, InterpFree>;
  double eval(const Interp& f, const std::vector<double>& ys, double x) const;

  bool log_scale_ = false;
  std::size_t base_ = 0;
  int seeds_ = 1;
  std::vector<double> xs_;
  std::vector<std::vector<double>> change_, variance_;  ///< [observable][value]
  std::vector<Interp> change_f_, variance_f_;
};

}  // namespace soilcal::doe
