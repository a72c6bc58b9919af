#include "doe/signature_curve.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "doe/residual_check.hpp"

namespace soilcal::doe {

namespace {

/// SE of mean(x) - mean(base): from the seed-paired differences where both ran the same >= 2
/// seeds, else the two means taken as independent.
double paired_change_se(const std::vector<double>& x, const std::vector<double>& base, double se_x, double se_base) {
  if (x.size() != base.size() || x.size() < 2) return std::hypot(se_x, se_base);
  std::vector<double> diff;
  for (std::size_t j = 0; j < x.size(); ++j) diff.push_back(x[j] - base[j]);
  return summarise(diff).sd / std::sqrt(static_cast<double>(diff.size()));
}

}  // namespace

CandidateSignature signature_from_replicates(std::string name, std::string parameter, bool log_scale,
                                             std::vector<double> values, std::size_t base_index,
                                             const std::vector<std::vector<std::vector<double>>>& replicates,
                                             const std::vector<double>& fallback_seed_sd, bool seed_paired) {
  const std::string where = "signature '" + name + "': ";
  if (replicates.size() != values.size()) throw std::invalid_argument(where + "replicates needs one row per value");
  if (base_index >= replicates.size()) throw std::invalid_argument(where + "base_index out of range");
  CandidateSignature s{std::move(name), std::move(parameter), log_scale, std::move(values), base_index, {}, {}, 0, {}};
  int seeds = 0;
  for (const auto& row : replicates) {
    if (row.size() != replicates[base_index].size())
      throw std::invalid_argument(where + "every value needs the same observables");
    std::vector<double> mean, se;
    for (std::size_t i = 0; i < row.size(); ++i) {
      const SampleSummary m = summarise(row[i]);
      const bool fallback = m.n < 2;
      if (fallback && !(i < fallback_seed_sd.size() && fallback_seed_sd[i] > 0))
        throw std::invalid_argument(where + "a one-seed mean needs fallback_seed_sd[" + std::to_string(i) + "] > 0");
      mean.push_back(m.mean);
      se.push_back((fallback ? fallback_seed_sd[i] : m.sd) / std::sqrt(static_cast<double>(m.n)));
      seeds = seeds == 0 ? m.n : std::min(seeds, m.n);
    }
    s.mean.push_back(std::move(mean));
    s.standard_error.push_back(std::move(se));
  }
  s.seeds = std::max(seeds, 1);
  if (!seed_paired) return s;
  for (std::size_t k = 0; k < replicates.size(); ++k) {
    std::vector<double> cse;
    for (std::size_t i = 0; i < replicates[k].size(); ++i)
      cse.push_back(k == base_index ? 0.0
                                    : paired_change_se(replicates[k][i], replicates[base_index][i],
                                                       s.standard_error[k][i], s.standard_error[base_index][i]));
    s.change_standard_error.push_back(std::move(cse));
  }
  return s;
}

SignatureCurve::SignatureCurve(const CandidateSignature& s, std::size_t observables)
    : log_scale_(s.log_scale), base_(s.base_index), seeds_(s.seeds) {
  const std::string where = "signature '" + s.name + "'";
  auto require = [&](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(where + ": " + what);
  };
  const std::size_t n = s.values.size();
  require(n >= 2, "values needs >= 2 entries");
  require(s.mean.size() == n && s.standard_error.size() == n, "mean and standard_error need one row per value");
  require(s.base_index < n, "base_index must be < " + std::to_string(n));
  require(s.seeds >= 1, "seeds must be >= 1");
  for (std::size_t k = 0; k < n; ++k) {
    const std::string row = std::string(1, '[').append(std::to_string(k)).append("]");
    require(s.mean[k].size() == observables && s.standard_error[k].size() == observables,
            "mean" + row + " and standard_error" + row + " need one entry per observable (" +
                std::to_string(observables) + ")");
    require(k == 0 || s.values[k] > s.values[k - 1], "values must be strictly ascending");
    require(std::isfinite(s.values[k]), "values must be finite");
    require(!s.log_scale || s.values[k] > 0, "log-scale values must be > 0");
    for (std::size_t i = 0; i < observables; ++i)
      require(std::isfinite(s.mean[k][i]) && s.standard_error[k][i] >= 0 && std::isfinite(s.standard_error[k][i]),
              "mean" + row + " must be finite and standard_error" + row + " >= 0");
    if (!s.change_standard_error.empty()) {
      require(s.change_standard_error.size() == n && s.change_standard_error[k].size() == observables,
              "change_standard_error" + row + " needs one entry per observable");
      for (double c : s.change_standard_error[k])
        require(c >= 0 && std::isfinite(c), "change_standard_error" + row + " must be >= 0");
    }
    xs_.push_back(to_axis(s.values[k]));
  }
  change_.assign(observables, {});
  variance_.assign(observables, {});
  for (std::size_t i = 0; i < observables; ++i) {
    const double se_base = s.standard_error[base_][i];
    for (std::size_t k = 0; k < n; ++k) {
      change_[i].push_back(s.mean[k][i] - s.mean[base_][i]);
      const double se =
          s.change_standard_error.empty() ? std::hypot(s.standard_error[k][i], se_base) : s.change_standard_error[k][i];
      variance_[i].push_back(k == base_ ? 0.0 : se * se);
    }
    change_f_.emplace_back(gsl_interp_alloc(gsl_interp_linear, n));
    variance_f_.emplace_back(gsl_interp_alloc(gsl_interp_linear, n));
    gsl_interp_init(change_f_.back().get(), xs_.data(), change_[i].data(), n);
    gsl_interp_init(variance_f_.back().get(), xs_.data(), variance_[i].data(), n);
  }
}

double SignatureCurve::to_axis(double value) const { return log_scale_ ? std::log(value) : value; }
double SignatureCurve::from_axis(double x) const { return log_scale_ ? std::exp(x) : x; }

double SignatureCurve::eval(const Interp& f, const std::vector<double>& ys, double x) const {
  // GSL reports a domain error outside [lo, hi]; the callers never extrapolate.
  return gsl_interp_eval(f.get(), xs_.data(), ys.data(), std::clamp(x, lo(), hi()), nullptr);
}

double SignatureCurve::change(std::size_t i, double x) const { return eval(change_f_[i], change_[i], x); }
double SignatureCurve::variance(std::size_t i, double x) const { return eval(variance_f_[i], variance_[i], x); }
double SignatureCurve::max_variance(std::size_t i) const {
  return *std::max_element(variance_[i].begin(), variance_[i].end());
}

}  // namespace soilcal::doe
