#pragma once
/// One simulation of a design point, as an executor runs it, and what comes back.

#include <atomic>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

namespace soilcal::service {

struct PointJob {
  std::int64_t run_id = 0, campaign_id = 0;
  std::string rig = "aor", preset = "quick";             ///< aor, shear (one direct shear test) or tillage (one pull)
  double normal_stress_kPa = 0;                          ///< shear: the consolidation stress
  double depth_m = 0, speed_m_s = 0;                     ///< tillage: working depth and travel speed
  nlohmann::json tool = nullptr;                         ///< tillage: triangles (tillage_json.hpp); null: the subsoiler
  std::string aor_estimator;                             ///< aor: the response's heap estimator; empty: the preset's
  std::string rolling;                                   ///< core RollingChoice name; empty: the preset's (epsd)
  std::string shear_rig;                                 ///< shear: core ShearResolution name; empty: the preset's
  nlohmann::json parameters = nlohmann::json::object();  ///< complete parameter set (paper names)
  std::uint64_t seed = 1;
  double time_limit_s = 900;
  int attempt = 1;  ///< 1 for the first try; a retry runs with a new seed (retry_seed)
};

struct PointResult {
  std::int64_t run_id = 0;
  bool ok = false;
  double response = 0;  ///< AoR in deg by the job's estimator (aor), peak shear strength in kPa (shear),
                        ///< stationary mean draft in N (tillage)
  nlohmann::json result = nlohmann::json::object();
  std::string error;
  double wall_s = 0;
};

/// Progress of a running job: fraction in [0, 1] and the phase name.
using ProgressSink = std::function<void(double fraction, const std::string& phase)>;

nlohmann::json to_json(const PointJob& job);
/// Throws std::invalid_argument naming the field on malformed input.
PointJob point_job_from_json(const nlohmann::json& j);
nlohmann::json to_json(const PointResult& result);
PointResult point_result_from_json(const nlohmann::json& j);

/// Runs the job's rig in this thread. Never throws: failures come back as ok = false with the
/// error (bad parameters, a diverging simulation, cancellation, the time limit).
PointResult run_point(const PointJob& job, const ProgressSink& progress, const std::atomic<bool>& cancel);

}  // namespace soilcal::service
