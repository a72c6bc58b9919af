// Why a campaign's verification failed, and what to try, with the numbers (issue 17): the
// verified means against the target band, the noise the campaign saw (seed sd of the
// verification replicates, residual sd of the screening), what the screening could detect,
// and the changes to the plan that would make the noise small enough.
#include <cmath>
#include <sstream>

#include "doe/hypothesis_tests.hpp"
#include "doe/power.hpp"
#include "service/pipeline/stages.hpp"

namespace soilcal::service {
using nlohmann::json;
namespace {

std::string fixed(double x, int digits = 2) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(digits);
  o << x;
  return o.str();
}

struct VerifyAttempt {
  int rank = 0;
  double mean = 0, sd = 0, p = 1;
  int n = 0;
  bool within_sd = false;
};

std::vector<VerifyAttempt> verify_attempts(const CampaignHistory& history) {
  std::vector<VerifyAttempt> out;
  for (const auto* s : history.all_done(StageKind::verification)) {
    const nlohmann::json a = json::parse(s->analysis_json);
    if (!a.contains("mean")) continue;
    const auto v = a.get<VerificationAnalysis>();
    const int rank = json::parse(s->design_json).get<VerificationDesign>().solution_rank;
    out.push_back({rank, v.response.mean, v.response.sd, v.p, v.response.n, v.within_target_sd});
  }
  return out;
}

// Pooled replicate sd of the verification points: the seed scatter of one parameter set.
std::pair<double, int> pooled_sd(const std::vector<VerifyAttempt>& attempts) {
  doe::VariancePool pool;
  for (const auto& a : attempts) pool.add(a.sd, a.n - 1);
  return {pool.sd(), static_cast<int>(pool.df())};
}

int screening_terms(const CampaignSpec& spec) { return static_cast<int>(spec.factors.size()) + 1; }

json noise_seen(const CampaignSpec& spec, const CampaignHistory& history, double seed_sd, int seed_df) {
  json noise{{"seed_sd_deg", seed_sd}, {"seed_sd_df", seed_df}};
  if (const auto pilot = history.analysis_if<PilotAnalysis>(StageKind::pilot)) {
    noise["pilot_seed_sd_deg"] = pilot->response.sd;
    noise["pilot_n"] = pilot->response.n;
  }
  const auto pb = history.analysis_if<ScreeningAnalysis>(StageKind::screening);
  if (!pb) return noise;
  noise["screening_residual_sd_deg"] = pb->residual_sd;
  noise["screening_runs"] = pb->runs;
  noise["screening_significant_factors"] = pb->significant_count;
  if (pb->runs - screening_terms(spec) >= 1)
    noise["screening_detectable_effect_deg"] =
        doe::minimum_detectable_effect(seed_sd, pb->runs, pb->runs - screening_terms(spec), spec.pb.alpha, 0.8);
  return noise;
}

json suggestions(const CampaignSpec& spec, const json& noise, double seed_sd) {
  json out = json::array();
  const double target_sd = spec.target.sd_deg;
  // Verification: the mean of n replicates must land within the measured sd; with a standard
  // error of a third of it, a set that is on target passes nearly always (|z| < 3).
  const int n_verify = doe::replicates_for_standard_error(seed_sd, target_sd / 3.0);
  if (n_verify > spec.verify.replicates)
    out.push_back({{"field", "plan.verify.replicates"},
                   {"value", n_verify},
                   {"why", "the seed sd of one parameter set is " + fixed(seed_sd) + " deg, so the mean of " +
                               std::to_string(spec.verify.replicates) + " replicates scatters by " +
                               fixed(seed_sd / std::sqrt(spec.verify.replicates)) + " deg against a band of +-" +
                               fixed(target_sd) + " deg; " + std::to_string(n_verify) + " replicates bring it to " +
                               fixed(target_sd / 3.0) + " deg"}});
  // Screening: replicates that detect plan.pb.detectable_deg (default 2 deg: the paper's
  // Box-Behnken effects are 1-3 deg).
  if (noise.contains("screening_runs")) {
    const int runs = noise.at("screening_runs").get<int>() / std::max(1, spec.pb.replicates);
    const int terms = screening_terms(spec);
    const double wanted_deg = spec.pb.detectable_deg;
    const int r = doe::replicates_for_effect(seed_sd, runs, terms, wanted_deg, spec.pb.alpha, 0.8);
    if (r > spec.pb.replicates)
      out.push_back(
          {{"field", "plan.pb.replicates"},
           {"value", r},
           {"why", "the screening detects effects of " + fixed(noise.value("screening_detectable_effect_deg", 0.0)) +
                       " deg or more (80 % power); " + std::to_string(r) + " replicates of each of its " +
                       std::to_string(runs) + " runs detect " + fixed(wanted_deg, 1) + " deg"}});
  }
  if (spec.preset == "quick")
    out.push_back(
        {{"field", "preset"},
         {"value", "standard"},
         {"why", "the quick preset is a smoke test, not a calibration: its coarse particles scatter the angle by " +
                     fixed(seed_sd) + " deg from seed to seed"}});
  return out;
}

void add_range_suggestion(json& out, const CampaignHistory& history, const CampaignSpec& spec) {
  const auto bb = history.analysis_if<SurfaceAnalysis>(StageKind::surface);
  if (!bb) return;
  const auto [lo, hi] = bb->predicted_range;
  if (!(spec.target.mean_deg < lo || spec.target.mean_deg > hi)) return;
  out.push_back({{"field", "factors"},
                 {"value", nullptr},
                 {"why", "the fitted surface spans " + fixed(lo) + "-" + fixed(hi) +
                             " deg over the Box-Behnken region and does not reach " + fixed(spec.target.mean_deg) +
                             " deg: widen the factor ranges"}});
}

}  // namespace

json verification_diagnosis(const CampaignSpec& spec, const CampaignHistory& history) {
  const auto attempts = verify_attempts(history);
  if (attempts.empty()) return nullptr;
  const auto [seed_sd, seed_df] = pooled_sd(attempts);
  json tried = json::array();
  std::string why = "No solution passed verification against " + fixed(spec.target.mean_deg) + " +- " +
                    fixed(spec.target.sd_deg) + " deg:";
  for (const auto& a : attempts) {
    const double offset = a.mean - spec.target.mean_deg;
    tried.push_back({{"solution_rank", a.rank},
                     {"mean_deg", a.mean},
                     {"sd_deg", a.sd},
                     {"n", a.n},
                     {"offset_deg", offset},
                     {"within_target_sd", a.within_sd},
                     {"welch_p", a.p}});
    why += " solution " + std::to_string(a.rank) + " gave " + fixed(a.mean) + " +- " + fixed(a.sd) +
           " deg (n = " + std::to_string(a.n) + ", " + (offset >= 0 ? "+" : "") + fixed(offset) + " deg, " +
           (a.within_sd ? "within" : "outside") + " the measured sd, Welch p = " + fixed(a.p, 3) + ");";
  }
  why.back() = '.';
  const json noise = noise_seen(spec, history, seed_sd, seed_df);
  json what = suggestions(spec, noise, seed_sd);
  add_range_suggestion(what, history, spec);
  return {{"why", why}, {"attempts", tried}, {"noise", noise}, {"what_to_try", what}};
}

}  // namespace soilcal::service
