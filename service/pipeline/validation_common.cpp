#include "service/pipeline/validation_common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "doe/residual_check.hpp"
#include "doe/scatter_model.hpp"

namespace soilcal::service::validation {
using nlohmann::json;

// the rolling model and the estimator are part of the test: runs that roll or read the heap
// another way are not twins
json shear_test(const CampaignSpec& spec, double sigma_kPa) {
  json test{{"rig", "shear"},
            {"preset", spec.preset},
            {"gamma_exponent", preset_gamma_exponent(spec.preset)},
            {"rolling", spec.rolling},
            {"normal_stress_kPa", sigma_kPa}};
  if (spec.validate.shear_rig != "preset") test["shear_rig"] = spec.validate.shear_rig;  // the default's key as before
  return test;
}
json aor_test(const CampaignSpec& spec) {
  return {{"rig", "aor"},
          {"preset", spec.preset},
          {"gamma_exponent", preset_gamma_exponent(spec.preset)},
          {"rolling", spec.rolling},
          {"estimator", spec.target.aor_estimator}};
}

store::NewPoint point(const json& coded, const ParameterSet& params, std::vector<std::int64_t> seeds,
                      const json& test) {
  return {coded.dump(), params.dump(), std::move(seeds), test.dump()};
}

std::int64_t shear_seed(const CampaignSpec& spec, std::size_t level, int replicate) {
  return static_cast<std::int64_t>(
      run_seed(spec.seed, seed_key(StageId{StageKind::shear_validation}), static_cast<int>(level), replicate));
}
std::int64_t aor_seed(const CampaignSpec& spec, int replicate) {
  return static_cast<std::int64_t>(run_seed(spec.seed, validation_aor_seed_key(), 0, replicate));
}
std::vector<std::int64_t> shear_seeds(const CampaignSpec& spec, std::size_t level, int n) {
  std::vector<std::int64_t> seeds;
  for (int r = 0; r < n; ++r) seeds.push_back(shear_seed(spec, level, r));
  return seeds;
}
std::vector<std::int64_t> aor_seeds(const CampaignSpec& spec, int n) {
  std::vector<std::int64_t> seeds;
  for (int r = 0; r < n; ++r) seeds.push_back(aor_seed(spec, r));
  return seeds;
}

int base_aor_seeds(const CampaignSpec& spec, std::size_t specimens) {
  return doe::simulated_seeds_for(static_cast<int>(specimens), spec.validate.aor_replicates, kMaxAorSeeds);
}

std::vector<double> Responses::mean_shear(std::size_t levels) const {
  std::vector<double> row;
  for (std::size_t j = 0; j < levels; ++j) {
    const auto it = shear.find(static_cast<int>(j));
    if (it == shear.end() || it->second.empty()) return {};
    row.push_back(sample_stats(it->second).mean);
  }
  return row;
}

double Responses::mean_aor() const { return aor.empty() ? std::nan("") : sample_stats(aor).mean; }

bool same_value(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(b)); }

ShearComparison compare(const CampaignSpec& spec, const ShearValidationDesign& ds, const Responses& r) {
  ShearComparison out;
  for (const auto& [j, values] : r.shear)
    for (double v : values) out.simulated.push_back({ds.levels_kPa.at(static_cast<std::size_t>(j)), v});
  out.comparison = doe::compare_envelopes(ds.measured_points, out.simulated, spec.validate.alpha);
  return out;
}

namespace {

doe::SampleSummary summary_of(const SampleStats& s) { return {s.mean, s.sd, s.n}; }

// Why a measured sample cannot be tested, or empty. A shear level's scatter is pooled with the
// other levels', so its own may be 0.
std::string untestable(const SampleStats& measured, std::size_t simulated_n, bool pooled) {
  if (measured.n < 2) return "fewer than 2 specimens measured";
  if (!pooled && !(measured.sd > 0)) return "the specimens measured show no scatter";
  if (simulated_n == 0) return "no simulated run finished";
  return "";
}

}  // namespace

ObservableSet observables(const ShearValidationDesign& ds, const std::map<int, std::vector<double>>& shear,
                          const SampleStats& aor) {
  ObservableSet set;
  auto add = [&](const std::string& name, double sigma_kPa, int level, const SampleStats& measured,
                 const SampleStats& simulated) {
    const std::string why = untestable(measured, static_cast<std::size_t>(simulated.n), level >= 0);
    if (!why.empty()) {
      set.left_out.push_back(name + ": " + why);
      return;
    }
    set.observables.push_back(
        {level < 0 ? kAorTest : kShearTest, sigma_kPa, summary_of(measured), summary_of(simulated)});
    set.level.push_back(level);
  };
  for (std::size_t j = 0; j < ds.levels_kPa.size(); ++j) {
    const double sigma = ds.levels_kPa[j];
    std::vector<double> specimens;
    for (const auto& p : ds.measured_points)
      if (same_value(p.normal_stress_kPa, sigma)) specimens.push_back(p.shear_kPa);
    const auto it = shear.find(static_cast<int>(j));
    const SampleStats simulated = it == shear.end() || it->second.empty() ? SampleStats{} : sample_stats(it->second);
    add(std::string(kShearTest) + " at " + std::to_string(static_cast<int>(sigma)) + " kPa", sigma, static_cast<int>(j),
        sample_stats(specimens), simulated);
  }
  // One scatter model of the shear test's normal stresses (doe/scatter_model), each level's sd the
  // model's: with 2-3 specimens a level's own sd has 1-2 df, and a t with so few is too
  // heavy-tailed to see a residual of several sd (issue 16: bonds of 2.5e5 Pa, 24 kPa of
  // residual, came out p = 0.09 unpooled).
  doe::share_scatter(set.observables, kShearTest);
  add(kAorTest, 0.0, -1, ds.aor_target, aor);
  return set;
}

ObservableSet observables(const ShearValidation& ds) {
  std::map<int, std::vector<double>> shear;
  for (const auto& p : ds.simulated_points)
    for (std::size_t j = 0; j < ds.design.levels_kPa.size(); ++j)
      if (same_value(p.normal_stress_kPa, ds.design.levels_kPa[j])) shear[static_cast<int>(j)].push_back(p.shear_kPa);
  return observables(ds.design, shear, ds.aor_base());
}

doe::AgreementCheck agreement(const CampaignSpec& spec, const ObservableSet& set, const doe::ResidualCheck& check) {
  std::vector<double> tolerances;
  for (const auto& o : set.observables)
    tolerances.push_back(o.test == kAorTest ? spec.validate.aor_tolerance_deg
                                            : std::max(spec.validate.shear_tolerance * std::abs(o.measured.mean), 0.1));
  return doe::check_agreement(check, tolerances);
}

std::vector<std::vector<double>> replicates_on(const ObservableSet& set, const Responses& r) {
  std::vector<std::vector<double>> out;
  for (int level : set.level) {
    const auto it = r.shear.find(level);
    out.push_back(level < 0 ? r.aor : it == r.shear.end() ? std::vector<double>{} : it->second);
  }
  return out;
}

std::string residual_summary(const doe::ResidualCheck& check) {
  std::string line;
  char buf[96];
  for (const auto& t : check.tests) {
    std::snprintf(buf, sizeof buf, "%s%s p = %.3g%s", line.empty() ? "" : ", ", t.test.c_str(), t.p,
                  t.significant ? " (fails)" : "");
    line += buf;
  }
  std::snprintf(buf, sizeof buf, "; joint p = %.3g", check.joint_p);
  return line + buf;
}

// The first level of each undetermined test that does not fit, and what standard error would.
std::string agreement_summary(const doe::AgreementCheck& check) {
  std::string line;
  for (const auto& t : check.tests) {
    line += (line.empty() ? "" : "; ") + t.test + " " + doe::to_string(t.verdict);
    if (t.verdict != doe::Agreement::undetermined) continue;
    const auto o = std::find_if(check.observables.begin(), check.observables.end(),
                                [&](const auto& x) { return x.test == t.test && !x.within; });
    if (o == check.observables.end()) continue;
    char buf[200];
    const std::string where =
        o->test == kAorTest ? "" : " at " + std::to_string(std::lround(o->normal_stress_kPa)) + " kPa";
    std::snprintf(buf, sizeof buf, ":%s the residual's %.0f %% interval [%.3g, %.3g] exceeds +- %.3g", where.c_str(),
                  100 * (1 - 2 * check.alpha), o->low, o->high, o->tolerance);
    line += buf;
    if (o->standard_error_needed > 0)
      std::snprintf(buf, sizeof buf, " (its standard error %.3g would need <= %.3g: more specimens or seeds)",
                    o->standard_error, o->standard_error_needed);
    else std::snprintf(buf, sizeof buf, " (the residual %.3g itself is beyond it)", 0.5 * (o->low + o->high));
    line += buf;
  }
  return line;
}

std::vector<std::int64_t> fresh_seeds(const CampaignSpec& spec, StageKind stage, int point, int n) {
  std::vector<std::int64_t> seeds;
  for (int r = 0; r < n; ++r)
    seeds.push_back(static_cast<std::int64_t>(run_seed(spec.seed, seed_key(StageId{stage}), point, r)));
  return seeds;
}

std::vector<double> level_errors(const doe::EnvelopeComparison& comparison) {
  std::vector<double> se;
  for (const auto& l : comparison.levels)
    se.push_back(std::max(l.standard_error_kPa, 0.01 * std::abs(l.measured_mean_kPa) + 1e-6));
  return se;
}

double aor_sd_floor(const SampleStats& target) { return std::max(target.sd, 0.1); }

}  // namespace soilcal::service::validation
