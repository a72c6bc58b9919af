// Stage 0 (pilot): the centre of the screening ranges run with several seeds. Its seed sd is the
// noise the screening must see through, so it sizes the screening's replicates for the effect
// the campaign wants to detect (issue 14; the power of a two-level design, doe/power.hpp:
// Montgomery, Design and Analysis of Experiments, 9th ed., Sec. 6.5).
#include <algorithm>
#include <cmath>

#include "doe/hypothesis_tests.hpp"
#include "doe/power.hpp"
#include "service/pipeline/screening_dataset.hpp"

namespace soilcal::service {
using nlohmann::json;

namespace {

constexpr double kPower = 0.8;

std::string fixed2(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", x);
  return b;
}

}  // namespace

StagePlan plan_pilot(const CampaignSpec& spec) {
  const StageId id{StageKind::pilot};
  json coded = json::object();
  std::map<std::string, double> natural;
  const auto factors = doe_factors(spec);
  for (std::size_t j = 0; j < factors.size(); ++j) {
    coded[factors[j].name] = 0.0;
    natural[spec.factors[j].parameter] = factors[j].to_natural(0.0);
  }
  StagePlan plan{id, json{{"replicates", spec.pilot.replicates}, {"coded", coded}}, {}};
  plan.points.push_back({coded.dump(), parameter_set(spec, natural).dump(),
                         replicate_seeds(spec.seed, seed_key(id), 0, spec.pilot.replicates)});
  return plan;
}

ScreeningSizing size_screening(const CampaignSpec& spec, double sigma_deg) {
  ScreeningSizing z;
  z.sigma_deg = sigma_deg;
  z.wanted_deg = spec.pb.detectable_deg;
  z.alpha = spec.pb.alpha;
  z.power = kPower;
  const int terms = static_cast<int>(spec.factors.size()) + 1;  // the main-effects model
  const int per_replicate = spec.pb.runs + spec.pb.center_points;
  const int max_replicates = std::max(1, spec.max_runs / per_replicate);
  // A noiseless pilot (sd 0) needs no replicates; the fit still needs residual df.
  const int wanted = sigma_deg > 0 ? doe::replicates_for_effect(sigma_deg, spec.pb.runs, terms, z.wanted_deg, z.alpha,
                                                                z.power, max_replicates + 1)
                                   : 1;
  z.replicates = std::clamp(wanted, 1, max_replicates);
  z.capped = wanted > max_replicates;
  z.runs = z.replicates * per_replicate;
  const int factorial = z.replicates * spec.pb.runs;
  z.detectable_deg = factorial - terms >= 1 && sigma_deg > 0
                         ? doe::minimum_detectable_effect(sigma_deg, factorial, factorial - terms, z.alpha, z.power)
                         : 0.0;
  if (z.detectable_deg > spec.target.sd_deg)
    z.warning =
        "the screening detects effects of " + fixed2(z.detectable_deg) + " deg or more (80 % power), more than " +
        "the measured sd of the physical test (" + fixed2(spec.target.sd_deg) + " deg): " +
        (z.capped ? "plan.max_runs (" + std::to_string(spec.max_runs) + ") caps the replicates; " : std::string()) +
        "a finer preset or more runs would see smaller effects";
  return z;
}

Analysed<PilotAnalysis> analyse_pilot(const CampaignSpec& spec, const Runs& runs) {
  const auto points = summarize_points(runs);
  if (points.empty() || points.front().response.n < 2)
    return analysis_failed<PilotAnalysis>("pilot: fewer than 2 finished runs, no seed sd to size the screening on");
  PilotAnalysis a{points.front().response, size_screening(spec, points.front().response.sd)};
  const ScreeningSizing& z = a.sizing;
  const doe::SdInterval ci = doe::sd_confidence_interval(a.response.sd, a.response.n);
  const std::string message = "pilot: seed sd " + fixed2(a.response.sd) + " deg (n = " + std::to_string(a.response.n) +
                              ", 95 % interval " + fixed2(ci.low) + "-" + fixed2(ci.high) + "); the screening runs " +
                              std::to_string(z.replicates) + " replicates (" + std::to_string(z.runs) +
                              " runs) and detects " + fixed2(z.detectable_deg) + " deg" +
                              (z.warning ? "; " + *z.warning : std::string());
  return {std::move(a), false, message};
}

}  // namespace soilcal::service
