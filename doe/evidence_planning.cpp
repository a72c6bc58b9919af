#include "doe/evidence_planning.hpp"

#include <gsl/gsl_interp.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "doe/power.hpp"

namespace soilcal::doe {
namespace {

double per_replicate_variance(const Observable& o) {
  const double sim = o.simulated.n >= 2 ? o.simulated.sd * o.simulated.sd : 0.0;
  return o.measured.sd * o.measured.sd + sim;
}

/// Fills replicates_for_power from sigma (per specimen and seed) and the difference.
void size_for_power(SeparationPoint& p, double sigma, const SeparationOptions& opt) {
  const double delta = std::abs(p.predicted_difference);
  p.reachable = false;
  p.replicates_for_power = opt.max_replicates;
  if (!(delta > 0)) return;
  for (int n = 2; n <= opt.max_replicates; ++n)
    if (minimum_detectable_effect(sigma, 4 * n, n - 1, opt.alpha, opt.power) <= delta) {
      p.replicates_for_power = n;
      p.reachable = true;
      return;
    }
}

/// Linear interpolation in the normal stress over the shear test's levels (ascending).
double at_stress(const std::vector<double>& stress, const std::vector<double>& ys, double s) {
  std::unique_ptr<gsl_interp, decltype(&gsl_interp_free)> f(gsl_interp_alloc(gsl_interp_linear, stress.size()),
                                                            &gsl_interp_free);
  gsl_interp_init(f.get(), stress.data(), ys.data(), stress.size());
  return gsl_interp_eval(f.get(), stress.data(), ys.data(), s, nullptr);
}

/// The extra normal stresses, each interpolated from the measured shear levels' points.
void add_extra_stresses(const std::vector<Observable>& obs, std::vector<SeparationPoint>& points,
                        const std::vector<double>& sigma, const SeparationOptions& opt) {
  if (opt.extra_normal_stresses_kPa.empty()) return;
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < obs.size(); ++i)
    if (obs[i].test == opt.shear_test) idx.push_back(i);
  std::sort(idx.begin(), idx.end(),
            [&](std::size_t l, std::size_t r) { return obs[l].normal_stress_kPa < obs[r].normal_stress_kPa; });
  std::vector<double> stress, diff, var, sig;
  for (std::size_t i : idx) {
    if (!stress.empty() && !(obs[i].normal_stress_kPa > stress.back()))
      throw std::invalid_argument("observables: '" + opt.shear_test + "' normal stresses must be distinct");
    stress.push_back(obs[i].normal_stress_kPa);
    diff.push_back(points[i].predicted_difference);
    var.push_back(points[i].standard_error * points[i].standard_error);
    sig.push_back(sigma[i]);
  }
  if (stress.size() < 2)
    throw std::invalid_argument("extra_normal_stresses_kPa: '" + opt.shear_test + "' needs >= 2 measured levels");
  for (double s : opt.extra_normal_stresses_kPa) {
    if (!(s >= stress.front() && s <= stress.back()))
      throw std::invalid_argument("extra_normal_stresses_kPa: " + std::to_string(s) + " kPa is outside the measured " +
                                  std::to_string(stress.front()) + "-" + std::to_string(stress.back()) + " kPa");
    SeparationPoint p{opt.shear_test, s, false, at_stress(stress, diff, s), std::sqrt(at_stress(stress, var, s))};
    p.z = p.standard_error > 0 ? std::abs(p.predicted_difference) / p.standard_error : 0.0;
    size_for_power(p, at_stress(stress, sig, s), opt);
    points.push_back(p);
  }
}

}  // namespace

SignaturePrecision signature_precision(const std::vector<Observable>& obs, const SignatureCurve& curve) {
  SignaturePrecision out;
  double worst_se = 0, worst_ref = 1;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const double se = std::sqrt(curve.max_variance(i));
    const double ref =
        std::max(std::abs(obs[i].measured.mean - obs[i].simulated.mean), std::sqrt(residual_variance(obs[i])));
    if (i == 0 || se / ref > out.worst_ratio) {
      out.worst_ratio = se / ref;
      out.worst_test = obs[i].test;
      out.worst_normal_stress_kPa = obs[i].normal_stress_kPa;
      worst_se = se;
      worst_ref = ref;
    }
  }
  out.too_noisy = out.worst_ratio > 1.0 / 3.0;
  // var(d) = (per-seed variance) / seeds, so the per-seed sd is se * sqrt(seeds).
  out.seeds_needed =
      replicates_for_standard_error(worst_se * std::sqrt(static_cast<double>(curve.seeds())), worst_ref / 3.0);
  return out;
}

Separation separate(const std::vector<Observable>& obs, const std::string& name_a, const SignatureCurve& a, double x_a,
                    const std::string& name_b, const SignatureCurve& b, double x_b, const SeparationOptions& opt) {
  if (!(opt.alpha > 0 && opt.alpha < 1) || !(opt.power > 0 && opt.power < 1))
    throw std::invalid_argument("separation: alpha and power must be in (0, 1)");
  Separation out{name_a, name_b, {}};
  std::vector<double> sigma;  // per specimen and seed, for the power calculation
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const double va = a.variance(i, x_a), vb = b.variance(i, x_b);
    SeparationPoint p{obs[i].test, obs[i].normal_stress_kPa, true, a.change(i, x_a) - b.change(i, x_b),
                      std::sqrt(residual_variance(obs[i]) + va + vb)};
    p.z = std::abs(p.predicted_difference) / p.standard_error;
    sigma.push_back(std::sqrt(per_replicate_variance(obs[i]) + va * a.seeds() + vb * b.seeds()));
    size_for_power(p, sigma.back(), opt);
    out.points.push_back(p);
  }
  add_extra_stresses(obs, out.points, sigma, opt);
  std::stable_sort(out.points.begin(), out.points.end(), [](const auto& l, const auto& r) { return l.z > r.z; });
  return out;
}

}  // namespace soilcal::doe
