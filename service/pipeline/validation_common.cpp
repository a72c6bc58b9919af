#include "service/pipeline/validation_common.hpp"

#include <algorithm>
#include <cmath>

namespace soilcal::service::validation {
using nlohmann::json;

json shear_test(const CampaignSpec& spec, double sigma_kPa) {
  return {{"rig", "shear"}, {"preset", spec.preset}, {"normal_stress_kPa", sigma_kPa}};
}
json aor_test(const CampaignSpec& spec) { return {{"rig", "aor"}, {"preset", spec.preset}}; }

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

std::vector<double> Responses::first_shear(std::size_t levels) const {
  std::vector<double> row;
  for (std::size_t j = 0; j < levels; ++j) {
    const auto it = shear.find(static_cast<int>(j));
    if (it == shear.end() || it->second.empty()) return {};
    row.push_back(it->second.front());
  }
  return row;
}

bool same_value(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(b)); }

ShearComparison compare(const CampaignSpec& spec, const ShearValidationDesign& ds, const Responses& r) {
  ShearComparison out;
  for (const auto& [j, values] : r.shear)
    for (double v : values) out.simulated.push_back({ds.levels_kPa.at(static_cast<std::size_t>(j)), v});
  out.comparison = doe::compare_envelopes(ds.measured_points, out.simulated, spec.validate.alpha);
  return out;
}

std::vector<double> level_errors(const doe::EnvelopeComparison& comparison) {
  std::vector<double> se;
  for (const auto& l : comparison.levels)
    se.push_back(std::max(l.standard_error_kPa, 0.01 * std::abs(l.measured_mean_kPa) + 1e-6));
  return se;
}

double aor_sd_floor(const SampleStats& target) { return std::max(target.sd, 0.1); }

}  // namespace soilcal::service::validation
