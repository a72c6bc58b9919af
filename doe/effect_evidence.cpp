#include "doe/effect_evidence.hpp"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_statistics_double.h>

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numeric>
#include <stdexcept>

namespace soilcal::doe {
namespace {

constexpr double kLog2Pi = 1.8378770664093453;  // ln(2 pi)
constexpr int kGrid = 200;

/// One data set (observed or a bootstrap replicate): per observable the residual, its variance
/// and, for the Student-t model, its degrees of freedom. The variance is one noise model for
/// every model compared, the base included: measured and calibrated-set replicates plus the
/// largest signature variance of any candidate there. A variance that moved with theta would let
/// a candidate "explain" a residual by claiming more noise where it is large.
struct Data {
  std::vector<double> r, v, log_c, nu;  ///< log_c: the density's constant; nu = 0: Gaussian
};

Data data_of(const std::vector<Observable>& obs, const std::vector<SignatureCurve>& curves, ResidualLikelihood model) {
  Data d;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    double signature = 0;
    for (const auto& c : curves) signature = std::max(signature, c.max_variance(i));
    const double v = residual_variance(obs[i]) + signature;
    const double nu = model == ResidualLikelihood::student_t ? residual_t_test(obs[i]).df : 0.0;
    d.r.push_back(obs[i].measured.mean - obs[i].simulated.mean);
    d.v.push_back(v);
    d.nu.push_back(nu);
    d.log_c.push_back(nu > 0 ? std::lgamma(0.5 * (nu + 1)) - std::lgamma(0.5 * nu) - 0.5 * std::log(nu * M_PI * v)
                             : -0.5 * (std::log(v) + kLog2Pi));
  }
  return d;
}

/// Log-likelihood of the residual when the model predicts the change d_i = change(i): the
/// scaled t density with nu_i df (the variance is estimated from a few replicates) or the
/// Gaussian one.
template <typename Change>
double log_likelihood_of(const Data& d, Change change) {
  double ll = 0;
  for (std::size_t i = 0; i < d.r.size(); ++i) {
    const double e = d.r[i] - change(i), q = e * e / d.v[i];
    ll += d.log_c[i] - (d.nu[i] > 0 ? 0.5 * (d.nu[i] + 1) * std::log1p(q / d.nu[i]) : 0.5 * q);
  }
  return ll;
}

double base_log_likelihood(const Data& d) {
  return log_likelihood_of(d, [](std::size_t) { return 0.0; });
}

double log_likelihood(const Data& d, const SignatureCurve& c, double x) {
  return log_likelihood_of(d, [&](std::size_t i) { return c.change(i, x); });
}

/// 1 - weighted SS after / before.
double explained_fraction(const Data& d, const SignatureCurve& c, double x) {
  double before = 0, after = 0;
  for (std::size_t i = 0; i < d.r.size(); ++i) {
    const double e = d.r[i] - c.change(i, x);
    before += d.r[i] * d.r[i] / d.v[i];
    after += e * e / d.v[i];
  }
  return before > 0 ? 1.0 - after / before : 0.0;
}

struct Fit {
  double x = 0, log_likelihood = 0;
};

/// Maximum likelihood over the simulated range: a grid (the curves are piecewise linear, so
/// the likelihood may have several local maxima), then NLopt COBYLA within the best grid cell.
Fit fit_candidate(const Data& d, const SignatureCurve& c) {
  Fit best{c.lo(), log_likelihood(d, c, c.lo())};
  const double step = (c.hi() - c.lo()) / kGrid;
  for (int g = 1; g <= kGrid; ++g) {
    const double x = g == kGrid ? c.hi() : c.lo() + g * step;
    const double ll = log_likelihood(d, c, x);
    if (ll > best.log_likelihood) best = {x, ll};
  }
  struct Ctx {
    const Data* d;
    const SignatureCurve* c;
  } ctx{&d, &c};
  nlopt::opt opt(nlopt::LN_COBYLA, 1);
  opt.set_lower_bounds(std::max(c.lo(), best.x - step));
  opt.set_upper_bounds(std::min(c.hi(), best.x + step));
  opt.set_max_objective(
      [](const std::vector<double>& x, std::vector<double>&, void* p) {
        const auto* k = static_cast<Ctx*>(p);
        return log_likelihood(*k->d, *k->c, x[0]);
      },
      &ctx);
  opt.set_xtol_abs(1e-6 * step);
  opt.set_maxeval(100);
  std::vector<double> x{best.x};
  double ll = best.log_likelihood;
  try {
    opt.optimize(x, ll);
  } catch (const std::exception&) {
    return best;  // a failed polish keeps the grid optimum
  }
  return ll > best.log_likelihood ? Fit{x[0], ll} : best;
}

// --- parametric bootstrap over specimens, seeds and signature seeds ----------------------------

struct RngFree {
  void operator()(gsl_rng* r) const { gsl_rng_free(r); }
};
using Rng = std::unique_ptr<gsl_rng, RngFree>;

/// A new sample of the same size: mean ~ N(mean, sd^2/n), sd^2 ~ sd^2 chi2(df)/df (df = sd_df).
SampleSummary redraw(const SampleSummary& s, gsl_rng* rng) {
  if (s.n < 2) return s;  // one seed: its scatter is unknown, it stays
  const double dof = sd_df(s);
  SampleSummary out = s;
  out.mean = s.mean + gsl_ran_gaussian(rng, s.sd / std::sqrt(static_cast<double>(s.n)));
  out.sd = std::max(s.sd * std::sqrt(gsl_ran_chisq(rng, dof) / dof), 1e-3 * s.sd);  // keeps a variance > 0
  return out;
}

/// Each mean ~ N(mean, se^2); with seed-paired changes the base mean's draw is shared and each
/// change gets its own N(0, change_se^2). SEs ~ se chi(seeds - 1) / sqrt(seeds - 1).
CandidateSignature redraw(const CandidateSignature& s, gsl_rng* rng) {
  CandidateSignature out = s;
  const bool paired = !s.change_standard_error.empty();
  const double dof = std::max(1, s.seeds - 1);
  auto scatter = [&] { return s.seeds >= 2 ? std::sqrt(gsl_ran_chisq(rng, dof) / dof) : 1.0; };
  const std::size_t b = s.base_index;
  for (std::size_t i = 0; i < s.mean[b].size(); ++i) {
    const double base_shift = gsl_ran_gaussian(rng, s.standard_error[b][i]);
    for (std::size_t k = 0; k < s.values.size(); ++k) {
      if (k == b) out.mean[k][i] += base_shift;
      else if (paired) out.mean[k][i] += base_shift + gsl_ran_gaussian(rng, s.change_standard_error[k][i]);
      else out.mean[k][i] += gsl_ran_gaussian(rng, s.standard_error[k][i]);
      out.standard_error[k][i] *= scatter();
      if (paired) out.change_standard_error[k][i] *= scatter();
    }
  }
  return out;
}

struct Draws {
  std::vector<std::vector<double>> explained, x, aicc;  ///< [candidate][replicate]
};

Draws bootstrap(const std::vector<Observable>& obs, const std::vector<CandidateSignature>& sigs,
                const EvidenceOptions& opt) {
  const int n = static_cast<int>(obs.size());
  Draws out{std::vector<std::vector<double>>(sigs.size()), std::vector<std::vector<double>>(sigs.size()),
            std::vector<std::vector<double>>(sigs.size())};
  Rng rng(gsl_rng_alloc(gsl_rng_mt19937));
  gsl_rng_set(rng.get(), static_cast<unsigned long>(opt.seed));
  for (int b = 0; b < opt.bootstrap_replicates; ++b) {
    std::vector<Observable> again = obs;
    for (auto& o : again) o.measured = redraw(o.measured, rng.get()), o.simulated = redraw(o.simulated, rng.get());
    std::vector<SignatureCurve> curves;
    for (const auto& s : sigs) curves.emplace_back(redraw(s, rng.get()), obs.size());
    const Data d = data_of(again, curves, opt.likelihood);
    for (std::size_t c = 0; c < sigs.size(); ++c) {
      const Fit f = fit_candidate(d, curves[c]);
      out.explained[c].push_back(explained_fraction(d, curves[c], f.x));
      out.x[c].push_back(f.x);
      out.aicc[c].push_back(aicc(f.log_likelihood, 1, n));
    }
  }
  return out;
}

/// Percentile interval of `level` (GSL quantiles of the sorted draws).
Interval percentile(std::vector<double> v, double level) {
  if (v.empty()) return {};
  std::sort(v.begin(), v.end());
  const double tail = 0.5 * (1.0 - level);
  return {gsl_stats_quantile_from_sorted_data(v.data(), 1, v.size(), tail),
          gsl_stats_quantile_from_sorted_data(v.data(), 1, v.size(), 1.0 - tail)};
}

}  // namespace

double aicc(double log_likelihood, int k, int n) {
  if (k < 0 || n <= k + 1) throw std::invalid_argument("aicc: needs observations > parameters + 1");
  return -2.0 * log_likelihood + 2.0 * k + 2.0 * k * (k + 1.0) / (n - k - 1.0);  // Burnham & Anderson 2002, Sec. 2.4
}

const char* to_string(EvidenceOutcome o) {
  switch (o) {
    case EvidenceOutcome::identified: return "identified";
    case EvidenceOutcome::nothing_to_add: return "nothing_to_add";
    case EvidenceOutcome::undetermined: return "undetermined";
    case EvidenceOutcome::unexplained: return "unexplained";
  }
  return "?";
}

namespace {

void check_options(const EvidenceOptions& o) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("evidence options: " + what);
  };
  require(o.alpha > 0 && o.alpha < 1, "alpha must be in (0, 1)");
  require(o.support_delta_aicc >= 0 && o.identify_delta_aicc >= 0, "AICc thresholds must be >= 0");
  require(o.bootstrap_replicates >= 0 && o.bootstrap_replicates <= 100000,
          "bootstrap_replicates must be in [0, 100000]");
  require(o.interval_level > 0 && o.interval_level < 1, "interval_level must be in (0, 1)");
}

// Whether the residual left after a candidate is still significant at every value of its range
// with the candidate's own signature variance there added to each observable's: if not, its
// signature is too noisy to rule it out, whatever the shared-sigma fit says. The variance goes
// where residual_variance reads it (the simulated sd from 2 seeds on, else the measured sd); it is
// taken as known, so the sd's df grows by Satterthwaite's rule, v'^2 / df' = v^2 / df (a signature
// SE pooled over many seeds and levels is well determined; the replicates' is not). Checked at 33
// points evenly spread over the range and at the fitted value x.
bool rules_out(const std::vector<Observable>& obs, const SignatureCurve& curve, double x, double alpha) {
  constexpr int kPoints = 32;
  auto significant_at = [&](double at) {
    std::vector<Observable> left = obs;
    for (std::size_t i = 0; i < left.size(); ++i) {
      left[i].measured.mean -= curve.change(i, at);
      SampleSummary& s = left[i].simulated.n >= 2 ? left[i].simulated : left[i].measured;
      const double v = s.sd * s.sd, v_added = v + s.n * curve.variance(i, at);
      s.df = static_cast<int>(std::min(1e6, std::round(sd_df(s) * (v_added / v) * (v_added / v))));
      s.sd = std::sqrt(v_added);
    }
    return check_residual(left, alpha).significant;
  };
  if (!significant_at(x)) return false;
  for (int k = 0; k <= kPoints; ++k)
    if (!significant_at(curve.lo() + (curve.hi() - curve.lo()) * k / kPoints)) return false;
  return true;
}

CandidateEvidence evaluate(const CandidateSignature& s, const SignatureCurve& curve, const Data& d,
                           const std::vector<Observable>& obs, double base_ll, double alpha) {
  const int n = static_cast<int>(obs.size());
  const Fit f = fit_candidate(d, curve);
  CandidateEvidence e;
  e.name = s.name;
  e.parameter = s.parameter;
  e.value = curve.from_axis(f.x);
  e.base_value = s.values[s.base_index];
  const double tol = 1e-3 * (curve.hi() - curve.lo());
  e.at_bound = f.x <= curve.lo() + tol || f.x >= curve.hi() - tol;
  e.log_likelihood = f.log_likelihood;
  e.aicc = aicc(f.log_likelihood, 1, n);
  e.gain_over_base = aicc(base_ll, 0, n) - e.aicc;
  e.likelihood_ratio = std::max(0.0, 2.0 * (f.log_likelihood - base_ll));
  // Wilks; with the base value on an end of the range half the chi2(1) tail (Self & Liang 1987).
  const bool base_on_edge = s.base_index == 0 || s.base_index + 1 == s.values.size();
  const double tail = e.likelihood_ratio > 0 ? gsl_cdf_chisq_Q(e.likelihood_ratio, 1.0) : 1.0;
  e.likelihood_ratio_p = base_on_edge && e.likelihood_ratio > 0 ? 0.5 * tail : tail;
  e.explained_fraction = explained_fraction(d, curve, f.x);
  for (std::size_t i = 0; i < obs.size(); ++i) e.predicted_change.push_back(curve.change(i, f.x));
  e.precision = signature_precision(obs, curve);
  e.ruled_out = rules_out(obs, curve, f.x, alpha);
  return e;
}

std::string percent(double f) { return std::to_string(static_cast<int>(std::lround(100 * f))) + "%"; }
std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

/// Percentile intervals of each candidate's explained fraction and value, and how often it has
/// the lowest AICc of all.
void summarise_draws(std::vector<CandidateEvidence>& all, const Draws& draws, const std::vector<SignatureCurve>& curves,
                     const EvidenceOptions& opt) {
  if (opt.bootstrap_replicates == 0 || all.empty()) return;  // intervals and frequencies stay 0
  for (std::size_t c = 0; c < all.size(); ++c) {
    all[c].explained_interval = percentile(draws.explained[c], opt.interval_level);
    const Interval x = percentile(draws.x[c], opt.interval_level);
    all[c].value_interval = {curves[c].from_axis(x.low), curves[c].from_axis(x.high)};
  }
  for (int b = 0; b < opt.bootstrap_replicates; ++b) {
    std::size_t lowest = 0;
    for (std::size_t c = 1; c < all.size(); ++c)
      if (draws.aicc[c][b] < draws.aicc[lowest][b]) lowest = c;
    all[lowest].selection_frequency += 1.0 / opt.bootstrap_replicates;
  }
}

/// The three-way decision (plus unexplained) on the candidates sorted by AICc.
void decide(EvidenceReport& r, const Draws& draws, const std::vector<std::size_t>& order, const EvidenceOptions& opt) {
  if (!r.residual.significant) {
    r.outcome = EvidenceOutcome::nothing_to_add;
    r.reason = "the residual is within the noise on every test (joint p = " + number(r.residual.joint_p) + ")";
    return;
  }
  std::string failed;
  for (const auto& t : r.residual.failed_tests) failed += (failed.empty() ? "" : ", ") + t;
  if (r.candidates.empty() || !r.candidates.front().explains) {
    // Unexplained only if every candidate is ruled out; one whose signature noise could hide the
    // residual is a contender (the seeds its signature needs: precision.seeds_needed).
    std::string open;
    for (const auto& c : r.candidates)
      if (!c.ruled_out) {
        r.contenders.push_back(c.name);
        open += (open.empty() ? "" : ", ") + c.name;
      }
    const std::string lead = "the residual is significant (" + failed + ") but no candidate beats the base model by " +
                             number(opt.support_delta_aicc) + " in AICc while explaining part of it";
    if (r.contenders.empty()) {
      r.outcome = EvidenceOutcome::unexplained;
      r.reason = lead + ", and every one leaves a significant residual within its signature's noise";
    } else {
      r.outcome = EvidenceOutcome::undetermined;
      r.reason = lead + "; the signatures of " + open +
                 " are too noisy to rule them out (the residual each leaves is within its noise)";
    }
    return;
  }
  const CandidateEvidence& best = r.candidates.front();
  r.contenders.push_back(best.name);
  for (std::size_t c = 1; c < r.candidates.size(); ++c)
    if (r.candidates[c].explains && r.candidates[c].delta_aicc < opt.identify_delta_aicc)
      r.contenders.push_back(r.candidates[c].name);
  bool margin_clear = true;  // only a runner-up that explains can blur the winner
  if (r.candidates.size() > 1) {
    std::vector<double> diff;
    for (std::size_t b = 0; b < draws.explained[order[0]].size(); ++b)
      diff.push_back(draws.explained[order[0]][b] - draws.explained[order[1]][b]);
    r.winner_margin = percentile(diff, opt.interval_level);
    margin_clear = diff.empty() || r.winner_margin.low > 0 || !r.candidates[1].explains;
    if (!margin_clear && r.contenders.size() == 1) r.contenders.push_back(r.candidates[1].name);
  }
  const std::string lead = best.name + " (" + best.parameter + " = " + number(best.value) + ", explains " +
                           percent(best.explained_fraction) + ")";
  if (!best.at_bound && r.contenders.size() == 1 && margin_clear) {
    r.outcome = EvidenceOutcome::identified;
    r.winner = 0;
    r.reason =
        failed + " residual: " + lead +
        (r.candidates.size() > 1 ? ", next " + r.candidates[1].name + " dAICc " + number(r.candidates[1].delta_aicc)
                                 : "");
    return;
  }
  r.outcome = EvidenceOutcome::undetermined;
  r.reason = failed + " residual: " + lead;
  if (r.contenders.size() > 1) {
    r.reason += "; within dAICc " + number(opt.identify_delta_aicc) + " or the bootstrap:";
    for (std::size_t i = 1; i < r.contenders.size(); ++i) r.reason += " " + r.contenders[i];
  }
  std::string extend;
  for (const auto& c : r.candidates)
    if (c.at_bound && std::find(r.contenders.begin(), r.contenders.end(), c.name) != r.contenders.end())
      extend += (extend.empty() ? "" : ", ") + c.parameter + " beyond " + number(c.value);
  if (!extend.empty()) r.reason += "; at the bound of the simulated range, extend " + extend;
}

}  // namespace

EvidenceReport weigh_evidence(const std::vector<Observable>& obs, const std::vector<CandidateSignature>& sigs,
                              const EvidenceOptions& opt) {
  check_options(opt);
  EvidenceReport r;
  r.residual = check_residual(obs, opt.alpha);
  r.observations = static_cast<int>(obs.size());
  if (r.observations < 3) throw std::invalid_argument("observables: AICc of a one-parameter effect needs >= 3");
  std::vector<SignatureCurve> curves;
  for (std::size_t c = 0; c < sigs.size(); ++c) {
    for (std::size_t e = 0; e < c; ++e)
      if (sigs[e].name == sigs[c].name) throw std::invalid_argument("candidates: name '" + sigs[c].name + "' twice");
    curves.emplace_back(sigs[c], obs.size());
  }
  const Data d = data_of(obs, curves, opt.likelihood);
  r.base_log_likelihood = base_log_likelihood(d);
  r.base_aicc = aicc(r.base_log_likelihood, 0, r.observations);

  std::vector<CandidateEvidence> all;
  for (std::size_t c = 0; c < sigs.size(); ++c)
    all.push_back(evaluate(sigs[c], curves[c], d, obs, r.base_log_likelihood, opt.alpha));
  const Draws draws = bootstrap(obs, sigs, opt);
  summarise_draws(all, draws, curves, opt);
  std::vector<std::size_t> order(sigs.size());
  std::iota(order.begin(), order.end(), 0);
  for (auto& c : all) c.explains = c.gain_over_base >= opt.support_delta_aicc && c.explained_fraction > 0;
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) {
    return all[a].explains != all[b].explains ? all[a].explains : all[a].aicc < all[b].aicc;
  });
  for (std::size_t c : order) r.candidates.push_back(all[c]);
  for (auto& c : r.candidates) c.delta_aicc = c.aicc - r.candidates.front().aicc;

  decide(r, draws, order, opt);
  if (r.outcome != EvidenceOutcome::undetermined) return r;
  SeparationOptions so = opt.separation;
  so.alpha = opt.alpha;
  const auto listed = [&](std::size_t c) {
    return std::find(r.contenders.begin(), r.contenders.end(), all[c].name) != r.contenders.end();
  };
  const std::size_t a = *std::find_if(order.begin(), order.end(), listed);  // contenders[0]
  for (std::size_t b : order) {
    if (b == a || !listed(b)) continue;
    r.separations.push_back(separate(obs, all[a].name, curves[a], curves[a].to_axis(all[a].value), all[b].name,
                                     curves[b], curves[b].to_axis(all[b].value), so));
  }
  return r;
}

}  // namespace soilcal::doe
