#include "service/campaign/synthetic_measurements.hpp"

#include <atomic>
#include <cmath>
#include <functional>
#include <mutex>
#include <random>
#include <stdexcept>
#include <thread>

#include "core/range_error.hpp"
#include "core/rigs/soil_parameters.hpp"
#include "service/campaign/campaign_spec.hpp"
#include "service/exec/point_job.hpp"
#include "service/pipeline/effect_catalogue.hpp"
#include "service/pipeline/stage_plan.hpp"

namespace soilcal::service {
using nlohmann::json;

namespace {

[[noreturn]] void bad(const std::string& field, const std::string& range) {
  throw std::invalid_argument("synth: " + field + " must be " + range);
}

/// "synth: <field> = <value> is outside the allowed range [lo, hi]" (core/range_error.hpp).
template <class T>
[[noreturn]] void out_of_range(const std::string& field, T value, const core::Interval& allowed) {
  core::throw_out_of_range("synth: " + field, value, allowed);
}

json with_hidden(json p, const std::vector<std::pair<std::string, double>>& hidden) {
  const auto names = effect_candidate_names();
  for (const auto& [name, value] : hidden) {
    if (std::find(names.begin(), names.end(), name) != names.end()) p = effect_candidate(name).apply(p, value);
    else if (core::find_parameter(name)) p[name] = value;
    else
      throw std::invalid_argument("synth: hidden effect '" + name + "' is neither an effect candidate nor a parameter");
  }
  return p;
}

}  // namespace

void SynthSpec::validate() const {
  if (normal_stress_kPa.empty() || normal_stress_kPa.size() > 20) bad("normal_stress_kPa", "a list of 1..20 stresses");
  for (double s : normal_stress_kPa)
    if (!(s > 0 && s <= 10000)) out_of_range("normal_stress_kPa", s, {'(', 0, 10000, ']'});
  if (specimens < 1 || specimens > 10) out_of_range("specimens", specimens, {'[', 1, 10, ']'});
  if (!(noise_kPa >= 0 && noise_kPa <= 100)) out_of_range("noise_kPa", noise_kPa, {'[', 0, 100, ']'});
  if (aor_replicates < 0 || aor_replicates > 20) out_of_range("aor_replicates", aor_replicates, {'[', 0, 20, ']'});
  if (!(aor_noise_deg >= 0 && aor_noise_deg <= 10)) out_of_range("aor_noise_deg", aor_noise_deg, {'[', 0, 10, ']'});
  if (threads < 1 || threads > 64) out_of_range("threads", threads, {'[', 1, 64, ']'});
  if (shear_rig != "preset" && shear_rig != "fine") bad("shear_rig", "preset or fine");
}

std::vector<std::pair<std::string, double>> parse_hidden_effects(const std::string& text) {
  std::vector<std::pair<std::string, double>> out;
  if (text.empty() || text == "none") return out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, end - start);
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0) throw std::invalid_argument("--hidden: '" + item + "' is not NAME=VALUE");
    try {
      std::size_t used = 0;
      const double v = std::stod(item.substr(eq + 1), &used);
      if (used != item.size() - eq - 1 || !std::isfinite(v)) throw std::invalid_argument("");
      out.emplace_back(item.substr(0, eq), v);
    } catch (const std::exception&) {
      throw std::invalid_argument("--hidden: the value of '" + item.substr(0, eq) + "' is not a number");
    }
    start = end + 1;
  }
  return out;
}

SynthResult synthesize(const SynthSpec& spec) {
  spec.validate();
  CampaignSpec defaults;
  json params = parameter_set(defaults, {});
  for (const auto& [k, v] : spec.base_parameters.items()) params[k] = v;
  params = with_hidden(params, spec.hidden);

  // One job per simulation; each its own seed, derived from the master seed and the job's keys.
  std::vector<PointJob> jobs;
  for (std::size_t j = 0; j < spec.normal_stress_kPa.size(); ++j)
    for (int r = 0; r < spec.specimens; ++r) {
      PointJob job;
      job.rig = "shear";
      job.preset = spec.preset;
      job.parameters = params;
      job.normal_stress_kPa = spec.normal_stress_kPa[j];
      job.shear_rig = spec.shear_rig;
      job.seed = run_seed(spec.seed, "synth_ds", static_cast<int>(j), r);
      jobs.push_back(job);
    }
  for (int r = 0; r < spec.aor_replicates; ++r) {
    PointJob job;
    job.rig = "aor";
    job.preset = spec.preset;
    job.parameters = params;
    job.seed = run_seed(spec.seed, "synth_aor", 0, r);
    jobs.push_back(job);
  }
  std::vector<PointResult> results(jobs.size());
  std::atomic<std::size_t> next{0};
  const std::atomic<bool> cancel{false};
  auto worker = [&] {
    for (std::size_t i; (i = next++) < jobs.size();) results[i] = run_point(jobs[i], {}, cancel);
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::min<int>(spec.threads, static_cast<int>(jobs.size())); ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();

  std::mt19937_64 rng(spec.seed ^ 0x5EEDull);
  std::normal_distribution<double> unit(0.0, 1.0);
  SynthResult out;
  json levels = json::array(), simulated = json::array(), aor = json::array(), aor_sim = json::array();
  std::size_t k = 0;
  for (double sigma : spec.normal_stress_kPa) {
    json strengths = json::array(), sims = json::array();
    for (int r = 0; r < spec.specimens; ++r, ++k) {
      if (!results[k].ok)
        throw std::runtime_error("synth: direct shear at " + std::to_string(sigma) +
                                 " kPa failed: " + results[k].error);
      sims.push_back(results[k].response);
      strengths.push_back(std::max(0.0, results[k].response + spec.noise_kPa * unit(rng)));
    }
    levels.push_back({{"normal_stress_kPa", sigma}, {"shear_strength_kPa", strengths}});
    simulated.push_back({{"normal_stress_kPa", sigma}, {"shear_strength_kPa", sims}});
  }
  for (int r = 0; r < spec.aor_replicates; ++r, ++k) {
    if (!results[k].ok)
      throw std::runtime_error("synth: AoR replicate " + std::to_string(r) + " failed: " + results[k].error);
    aor_sim.push_back(results[k].response);
    aor.push_back(std::clamp(results[k].response + spec.aor_noise_deg * unit(rng), 5.0, 85.0));
  }
  out.measurements = {{"direct_shear", levels}};
  if (spec.aor_replicates > 0) out.measurements["angle_of_repose"] = {{"replicates_deg", aor}};
  json hidden = json::object();
  for (const auto& [name, value] : spec.hidden) hidden[name] = value;
  out.truth = {{"parameters", params},
               {"hidden", hidden},
               {"preset", spec.preset},
               {"seed", spec.seed},
               {"specimens", spec.specimens},
               {"noise_kPa", spec.noise_kPa},
               {"aor_noise_deg", spec.aor_noise_deg}};
  out.simulated = {{"direct_shear", simulated}, {"angle_of_repose_deg", aor_sim}};
  return out;
}

}  // namespace soilcal::service
