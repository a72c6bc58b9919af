#pragma once
/// What every stage of a campaign produces and consumes.
///
/// A stage is planned (a design: points with their parameter sets and replicate seeds), its runs
/// are executed, then it is analysed. Plans and analyses are pure functions of the spec and of
/// the stored runs of earlier stages, so a restarted service recomputes nothing it has not got.

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "service/campaign/campaign_spec.hpp"
#include "service/pipeline/analyses.hpp"
#include "service/pipeline/stage_kind.hpp"
#include "store/campaign_store.hpp"

namespace soilcal::service {

struct StagePlan {
  StageId id;
  nlohmann::json design;  ///< the stage's typed design as JSON (analysis_json.hpp)
  std::vector<store::NewPoint> points;
};

/// A stage's analysis, or why it could not be made.
template <class Analysis>
struct Analysed {
  std::optional<Analysis> analysis;  ///< none: the stage could not be analysed (message says why)
  bool failed = false;               ///< the campaign cannot go on
  std::string message;               ///< one line for the event log
};
template <class Analysis>
Analysed<Analysis> analysis_failed(std::string message) {
  return {std::nullopt, true, std::move(message)};
}

/// The stored outcome of analysing a finished stage.
struct StageAnalysis {
  nlohmann::json analysis;  ///< shown by the API and the page
  bool failed = false;
  std::string message;
};
/// The stored form of a typed analysis ({"error": message} when there is none).
template <class Analysis>
StageAnalysis stored(const Analysed<Analysis>& a) {
  return {a.analysis ? nlohmann::json(*a.analysis) : nlohmann::json{{"error", a.message}}, a.failed, a.message};
}

/// Seed of replicate `replicate` of point `point` of the stage with seed key `key` (seed_key()):
/// splitmix64 of the master seed and the three keys, so every run of a campaign has its own
/// reproducible seed.
std::uint64_t run_seed(std::uint64_t master, const std::string& key, int point, int replicate);
/// The replicate seeds 0 .. n-1 of one point.
std::vector<std::int64_t> replicate_seeds(std::uint64_t master, const std::string& key, int point, int n);
/// Seed of a retry after `attempt` failures.
std::uint64_t retry_seed(std::uint64_t seed, int attempt);

/// The surface-energy exponent K a preset coarse-grains with (core::aor_coarse_graining), as part
/// of a point's test JSON: a finished run is reused for an identical one (same parameters, test
/// and seed), and a run made before a preset changed its K (standard: 1.5 until 2026-12-24) is
/// not the twin of one made after. Throws std::invalid_argument for an unknown preset.
double preset_gamma_exponent(const std::string& preset);

/// A run that finished with a response.
bool finished_ok(const store::RunRecord& run);
/// The coded factor values of a point (stored as JSON) read back.
std::map<std::string, double> coded_values(const store::RunRecord& run);

/// Replicates of each point: the responses of finished runs, by point index.
struct PointSummary {
  int index = 0;
  SampleStats response;
  nlohmann::json coded, params;
};
std::vector<PointSummary> summarize_points(const std::vector<store::RunRecord>& runs);

}  // namespace soilcal::service
