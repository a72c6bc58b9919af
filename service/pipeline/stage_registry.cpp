#include "service/pipeline/stage_registry.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "service/json/tillage_json.hpp"
#include "service/pipeline/validation_common.hpp"

namespace soilcal::service {
using nlohmann::json;

namespace {

template <class T>
T design_of(const StageContext& c) {
  return json::parse(c.stage.design_json).get<T>();
}
template <class T>
T analysis_of(const StageContext& c) {
  return json::parse(c.stage.analysis_json).get<T>();
}
NextStage done() { return {}; }
NextStage then(StagePlan plan) { return {std::move(plan), {}, std::nullopt}; }

// Normal stresses of the validation, as far as the spec tells (4 otherwise).
int shear_levels(const CampaignSpec& spec) {
  if (spec.measurements.is_object() && spec.measurements.contains("direct_shear"))
    return static_cast<int>(spec.measurements["direct_shear"].size());
  return 4;
}
// The ds stage's AoR runs of a given calibrated set, from the AoR specimens the spec carries.
int aor_base_runs(const CampaignSpec& spec) {
  std::size_t specimens = 0;
  if (spec.measurements.is_object() && spec.measurements.contains("angle_of_repose")) {
    const nlohmann::json& aor = spec.measurements["angle_of_repose"];
    if (aor.is_object() && aor.contains("replicates_deg") && aor["replicates_deg"].is_array())
      specimens = aor["replicates_deg"].size();
  }
  return validation::base_aor_seeds(spec, specimens);
}
bool calibrates(const CampaignSpec& spec) { return spec.calibrated.empty(); }
bool validates(const CampaignSpec& spec) {
  const bool shear_given = spec.measurements.is_object() && spec.measurements.contains("direct_shear");
  return spec.validate.enabled && (shear_given || !spec.calibrated.empty());
}
bool only_on_finding(const CampaignSpec&) { return false; }

// ---- the calibration ----

bool pilots(const CampaignSpec& spec) { return calibrates(spec) && spec.pilot.replicates > 0; }

StageDefinition pilot() {
  return {StageKind::pilot, [](const StageContext& c) { return stored(analyse_pilot(c.spec, c.runs)); },
          [](const StageContext& c) {
            return then(plan_screening(c.spec, analysis_of<PilotAnalysis>(c).sizing.replicates));
          },
          [](const CampaignSpec& s) { return s.pilot.replicates; }, pilots};
}

// A screening whose detectable effect exceeds plan.pb.detectable_deg is run again with more replicates
// (pb_2, pb_3), then the path starts from the last round.
NextStage after_screening(const StageContext& c) {
  const auto a = analysis_of<ScreeningAnalysis>(c);
  const int attempt = parse_stage_name(c.stage.name).value().attempt + 1;
  if (auto more = plan_more_screening_replicates(c.spec, a, attempt)) {
    char line[160];
    std::snprintf(line, sizeof line,
                  "the screening detects %.2f deg, more than plan.pb.detectable_deg (%.2f): %s adds replicates",
                  *a.detectable_effect_deg, c.spec.pb.detectable_deg, stage_name(more->id).c_str());
    NextStage next = then(std::move(*more));
    next.event = line;
    return next;
  }
  return then(plan_path(c.spec, c.runs, a));
}

StageDefinition screening() {
  return {StageKind::screening, [](const StageContext& c) { return stored(analyse_screening(c.spec, c.runs)); },
          after_screening, [](const CampaignSpec& s) { return (s.pb.runs + s.pb.center_points) * s.pb.replicates; },
          calibrates};
}

bool checks_path(const CampaignSpec& spec) { return calibrates(spec) && spec.sa.check_replicates > 0; }

// The surface centred on `step`, its replicates sized by the seed noise the campaign has seen;
// without a pilot (the quick preset's smoke test) plan.bb.replicates.
NextStage surface_on(const StageContext& c, const PathDesign& path, int step) {
  NextStage next = then(plan_surface(c.spec, path, step, pilots(c.spec) ? pooled_seed_noise(c.history) : std::nullopt));
  if (const auto z = next.plan->design.get<SurfaceDesign>().sizing) {
    char line[240];
    std::snprintf(line, sizeof line,
                  "the surface runs %d replicates: seed sd %.2f deg (%d df, pooled), mean prediction SE %.2f deg at "
                  "its least precise run (plan.bb.prediction_se_deg %.2f%s)",
                  z->replicates, z->noise.sd_deg, z->noise.df, z->se_deg, z->wanted_se_deg,
                  z->capped ? "; capped by plan.max_runs" : "");
    next.event = line;
  }
  return next;
}

StageDefinition path() {
  return {StageKind::path,
          [](const StageContext& c) { return stored(analyse_path(c.spec, c.runs, design_of<PathDesign>(c))); },
          [](const StageContext& c) {
            const auto design = design_of<PathDesign>(c);
            const auto a = analysis_of<PathAnalysis>(c);
            return checks_path(c.spec) ? then(plan_path_check(c.spec, design, a)) : surface_on(c, design, a.best_step);
          },
          [](const CampaignSpec& s) { return s.sa.steps * s.sa.replicates; }, calibrates};
}

StageDefinition path_check() {
  return {
      StageKind::path_check,
      [](const StageContext& c) { return stored(analyse_path_check(c.spec, c.runs, design_of<PathCheckDesign>(c))); },
      [](const StageContext& c) {
        const auto path = c.history.design<PathDesign>(StageKind::path);
        return surface_on(c, path, analysis_of<PathCheckAnalysis>(c).chosen_step);
      },
      [](const CampaignSpec& s) { return std::min(3, s.sa.steps) * s.sa.check_replicates; }, checks_path};
}

int surface_runs(const CampaignSpec& s) {
  const int k = std::min<int>(s.pb.max_factors, static_cast<int>(s.factors.size()));
  const int edges = k == 2 ? 8 : k == 3 ? 12 : k == 4 ? 24 : k == 5 ? 40 : k == 6 ? 48 : 56;
  return (edges + s.bb.center_points) * s.bb.replicates;
}

// A surface noisier than the campaign's pooled sd runs again with more replicates (bb_2); the
// verification then takes the last round's solutions.
NextStage after_surface(const StageContext& c) {
  const auto design = design_of<SurfaceDesign>(c);
  const auto a = analysis_of<SurfaceAnalysis>(c);
  const int attempt = parse_stage_name(c.stage.name).value().attempt + 1;
  const auto path = c.history.design<PathDesign>(StageKind::path);
  if (auto more = plan_more_surface_replicates(c.spec, path, design, a, attempt)) {
    char line[240];
    std::snprintf(line, sizeof line,
                  "the surface's pure error (sd %.2f deg, %d df) leaves its prediction SE above "
                  "plan.bb.prediction_se_deg (%.2f): %s runs %d replicates",
                  a.pure_error->sd_deg, a.pure_error->df, c.spec.bb.prediction_se_deg, stage_name(more->id).c_str(),
                  more->design.get<SurfaceDesign>().replicates);
    NextStage next = then(std::move(*more));
    next.event = line;
    return next;
  }
  NextStage next = then(plan_verification(c.spec, a, 1));
  for (const auto& s : a.solutions) next.solutions.push_back(json(s).dump());
  return next;
}

StageDefinition surface() {
  return {StageKind::surface,
          [](const StageContext& c) { return stored(analyse_surface(c.spec, c.runs, design_of<SurfaceDesign>(c))); },
          after_surface, surface_runs, calibrates};
}

// Every verification so far as an observation of the surface: its point and mean, counted as
// its replicates (the earlier attempts from the history, this one from its own analysis).
std::vector<SurfaceObservation> verified_points(const StageContext& c) {
  std::vector<SurfaceObservation> out;
  for (const store::StageRecord* s : c.history.all_done(StageKind::verification)) {
    const auto analysis = nlohmann::json::parse(s->analysis_json);
    if (s->id == c.stage.id || !analysis.contains("mean")) continue;  // this one, or one that failed
    const auto d = nlohmann::json::parse(s->design_json).get<VerificationDesign>();
    const auto v = analysis.get<VerificationAnalysis>();
    out.push_back({d.solution.coded, v.response.mean, v.response.n});
  }
  const auto a = analysis_of<VerificationAnalysis>(c);
  out.push_back({design_of<VerificationDesign>(c).solution.coded, a.response.mean, a.response.n});
  return out;
}

// A failed solution is followed by the best one of the surface refitted with the verifications'
// runs (refitted_solution), or by the surface's next solution when the refit has none; the
// verified (or last) one goes on to the direct shear validation when there are measurements.
NextStage after_verification(const StageContext& c) {
  const auto design = design_of<VerificationDesign>(c);
  const auto a = analysis_of<VerificationAnalysis>(c);
  const auto surface = c.history.analysis<SurfaceAnalysis>(StageKind::surface);
  const int attempt = design.solution_rank;
  if (!a.passed && attempt < c.spec.verify.max_attempts) {
    const std::optional<TargetSolution> refit =
        refitted_solution(c.spec, c.history.design<SurfaceDesign>(StageKind::surface), surface, verified_points(c));
    char line[240];
    if (refit) {
      NextStage next = then(plan_verification(c.spec, *refit, attempt + 1));
      std::snprintf(line, sizeof line,
                    "solution %d failed verification (%.2f deg); trying the surface refitted with its runs: "
                    "a solution predicted at %.2f deg (95 %% PI %.2f-%.2f)",
                    attempt, a.response.mean, refit->predicted, refit->pi_low, refit->pi_high);
      next.event = line;
      return next;
    }
    if (attempt < static_cast<int>(surface.solutions.size())) {
      NextStage next = then(plan_verification(c.spec, surface, attempt + 1));
      next.event = "solution " + std::to_string(attempt) + " failed verification; trying solution " +
                   std::to_string(attempt + 1);
      return next;
    }
  }
  const Measurements m = c.measurements();
  if (!can_validate(c.spec, m)) return done();
  return then(plan_shear_validation(c.spec, {design.solution.parameters, m, a.response}));
}

StageDefinition verification() {
  return {StageKind::verification, [](const StageContext& c) { return stored(analyse_verification(c.spec, c.runs)); },
          after_verification, [](const CampaignSpec& s) { return s.verify.replicates; }, calibrates};
}

// ---- the validation ----

// A residual significant near its threshold is re-checked on more seeds (ds_2) before the loop
// looks for an effect; a significant one goes on to the effects.
NextStage after_shear_validation(const StageContext& c) {
  const auto ds = analysis_of<ShearValidation>(c);
  const int attempt = parse_stage_name(c.stage.name).value().attempt + 1;
  if (auto more = plan_residual_recheck(c.spec, ds, attempt)) {
    const ResidualRecheck recheck = *more->design.get<ShearValidationDesign>().recheck;
    std::string tests;
    for (const auto& t : recheck.tests) tests += (tests.empty() ? "" : ", ") + t;
    char line[200];
    std::snprintf(line, sizeof line,
                  "the residual is significant at %.2f of its threshold (%s): %s re-checks it on twice the seeds",
                  recheck.margin, tests.c_str(), stage_name(more->id).c_str());
    NextStage next = then(std::move(*more));
    next.event = line;
    return next;
  }
  return ds.significant ? then(plan_effects(c.spec, ds)) : done();
}

StageDefinition shear_validation() {
  return {StageKind::shear_validation,
          [](const StageContext& c) {
            return stored(analyse_shear_validation(c.spec, c.runs, design_of<ShearValidationDesign>(c)));
          },
          after_shear_validation,
          [](const CampaignSpec& s) {
            return shear_levels(s) * s.validate.replicates + (s.calibrated.empty() ? 0 : aor_base_runs(s));
          },
          validates};
}

// An effect identified on a signature too noisy to pin its value, or an undetermined outcome whose
// contenders' signatures are too noisy, is weighed again on more seeds (effects_2, ...: each has
// more seeds than the one before, at most plan.validate.max_effect_seeds, so the chain is
// bounded); an identified effect is then recalibrated; otherwise the loop ends.
NextStage after_effects(const StageContext& c) {
  const auto e = analysis_of<EffectsAnalysis>(c);
  const auto ds = c.history.analysis<ShearValidation>(StageKind::shear_validation);
  const int attempt = parse_stage_name(c.stage.name).value().attempt + 1;
  if (auto more = plan_more_effect_seeds(c.spec, ds, e, attempt)) return then(std::move(*more));
  if (e.chosen) return then(plan_recalibration(c.spec, ds, e));
  return done();
}

StageDefinition effects() {
  return {
      StageKind::effects,
      [](const StageContext& c) {
        return stored(analyse_effects(c.spec, c.runs, c.history.analysis<ShearValidation>(StageKind::shear_validation),
                                      design_of<EffectsDesign>(c)));
      },
      after_effects,
      [](const CampaignSpec& s) {
        return (1 + 2 * static_cast<int>(s.validate.candidates.size())) * (shear_levels(s) + 1) *
               s.validate.effect_seeds;
      },
      only_on_finding};
}

StageDefinition recalibration() {
  return {StageKind::recalibration,
          [](const StageContext& c) {
            return stored(analyse_recalibration(c.spec, c.runs, design_of<RecalibrationDesign>(c),
                                                c.history.analysis<ShearValidation>(StageKind::shear_validation),
                                                c.history.analysis<EffectsAnalysis>(StageKind::effects)));
          },
          [](const StageContext& c) {
            return then(plan_confirmation(c.spec, c.history.analysis<ShearValidation>(StageKind::shear_validation),
                                          analysis_of<Recalibration>(c)));
          },
          [](const CampaignSpec& s) { return 3 * (shear_levels(s) + 1) * s.validate.max_effect_seeds; },
          only_on_finding};
}

StageDefinition confirmation() {
  return {
      StageKind::confirmation,
      [](const StageContext& c) {
        return stored(analyse_confirmation(c.spec, c.runs, design_of<ConfirmationDesign>(c),
                                           c.history.analysis<ShearValidation>(StageKind::shear_validation)));
      },
      [](const StageContext&) { return done(); },
      [](const CampaignSpec& s) { return shear_levels(s) * s.validate.confirm_replicates + s.validate.aor_replicates; },
      only_on_finding};
}

// ---- the use of the calibrated soil ----

StageDefinition tillage() {
  return {StageKind::tillage,
          [](const StageContext& c) { return stored(analyse_tillage(c.runs, design_of<TillageDesign>(c))); },
          [](const StageContext&) { return done(); }, [](const CampaignSpec&) { return 0; }, only_on_finding};
}

}  // namespace

const std::vector<StageDefinition>& stage_table() {
  static const std::vector<StageDefinition> table{
      pilot(),   screening(),     path(),         path_check(), surface(), verification(), shear_validation(),
      effects(), recalibration(), confirmation(), tillage()};
  return table;
}

const StageDefinition& stage_definition(StageKind kind) {
  for (const auto& d : stage_table())
    if (d.kind == kind) return d;
  throw std::logic_error("stage kind without a row in the stage table");
}

const StageDefinition& stage_definition(const store::StageRecord& stage) {
  const auto id = parse_stage_name(stage.name);
  if (!id) throw std::runtime_error("no stage is called '" + stage.name + "'");
  return stage_definition(id->kind);
}

std::variant<StagePlan, std::string> first_stage(const CampaignSpec& spec, const Measurements& measured) {
  if (pilots(spec)) return plan_pilot(spec);
  if (spec.calibrated.empty()) return plan_screening(spec);
  // Validate a given parameter set: no AoR calibration.
  if (!can_validate(spec, measured))
    return std::string(
        "calibrated_parameters given but no direct shear measurements (>= 2 normal stresses) to "
        "validate them on");
  return plan_shear_validation(spec, {parameter_set(spec, spec.calibrated), measured, std::nullopt});
}

}  // namespace soilcal::service
