#pragma once
/// The stages of a campaign as typed functions, one file each (stage_registry.hpp ties them
/// together). Liu et al. 2023: screening (Sec. 2.6, Table 2), steepest path (Table 3),
/// Box-Behnken and the solve (Tables 4-5), verification (Sec. 3.3); then the validation on the
/// direct shear test (Sec. 3.4-3.5):
///
///   ds       the calibrated set at every measured normal stress (replicate seeds), and its AoR
///            when no verification stage measured it; analysis: every measured test's residual,
///            per test and jointly (doe residual_check), and the envelope comparison.
///   effects  every catalogue candidate at its signature values, seed-paired with the ds stage
///            (plan.validate.effect_seeds seeds); analysis: doe weigh_evidence (AICc, intervals,
///            bound flags) ending identified, nothing_to_add, undetermined or unexplained.
///            effects_2, ...: the same on more seeds when undetermined on too noisy signatures.
///   recal    the identified effect at three values around its attributed value; analysis:
///            fitted curves per normal stress and NLopt on the joint misfit of both tests.
///   confirm  the recalibrated set on fresh seeds (its own seed key); analysis: the errors and
///            the residual check after.
///   tillage  on request once the campaign is done: the calibrated set in the subsoiler bin at
///            each depth x speed; analysis: draft per condition and its trends.

#include <optional>
#include <vector>

#include "service/campaign/measurements.hpp"
#include "service/campaign/tillage_request.hpp"
#include "service/pipeline/campaign_history.hpp"
#include "service/pipeline/stage_plan.hpp"

namespace soilcal::service {

using Runs = std::vector<store::RunRecord>;

// ---- pilot ----
/// The centre of the screening ranges with plan.pilot.replicates seeds.
StagePlan plan_pilot(const CampaignSpec& spec);
/// The seed sd and the screening's replicates sized from it.
Analysed<PilotAnalysis> analyse_pilot(const CampaignSpec& spec, const Runs& runs);
/// Replicates of the screening so that an effect of plan.pb.detectable_deg is detected with 80 %
/// power at plan.pb.alpha against noise `sigma_deg`, capped by plan.max_runs.
ScreeningSizing size_screening(const CampaignSpec& spec, double sigma_deg);

// ---- pb ----
/// The screening with plan.pb.replicates, or `replicates` (sized by the pilot); round `attempt`
/// (pb, pb_2, ...) runs the same points on the same first seeds.
StagePlan plan_screening(const CampaignSpec& spec, std::optional<int> replicates = std::nullopt, int attempt = 1);
Analysed<ScreeningAnalysis> analyse_screening(const CampaignSpec& spec, const Runs& runs);
/// When a screening's detectable effect exceeds plan.pb.detectable_deg, the next round (pb_<attempt>) with
/// the replicates its own error term asks for: the pilot measured the noise at the centre only,
/// and the corners of strong cohesion scatter more. nullopt when it detects enough, or
/// plan.max_runs allows no more replicates than it had, or after round 3, or without a pilot
/// (plan.pilot.replicates = 0: the replicates are the spec's).
std::optional<StagePlan> plan_more_screening_replicates(const CampaignSpec& spec, const ScreeningAnalysis& screening,
                                                        int attempt);

// ---- sa ----
StagePlan plan_path(const CampaignSpec& spec, const Runs& screening_runs, const ScreeningAnalysis& screening);
Analysed<PathAnalysis> analyse_path(const CampaignSpec& spec, const Runs& runs, const PathDesign& design);

// ---- bb ----
/// The path's best step and its neighbours with plan.sa.check_replicates fresh seeds each.
StagePlan plan_path_check(const CampaignSpec& spec, const PathDesign& path, const PathAnalysis& path_analysis);
Analysed<PathCheckAnalysis> analyse_path_check(const CampaignSpec& spec, const Runs& runs,
                                               const PathCheckDesign& design);

/// The seed sd pooled over the replicated points the campaign ran before its surface (pilot,
/// replicated screening's error term, path, path check); nullopt when none was replicated.
std::optional<SeedNoise> pooled_seed_noise(const CampaignHistory& history);
/// The Box-Behnken (or face-centred CCD) design centred on the path point `centre_step`. With a
/// seed noise and plan.bb.prediction_se_deg > 0 its runs are replicated so that the mean
/// prediction at each has at most that standard error (SurfaceSizing); otherwise
/// plan.bb.replicates.
StagePlan plan_surface(const CampaignSpec& spec, const PathDesign& path, int centre_step,
                       const std::optional<SeedNoise>& noise = std::nullopt, int attempt = 1);
/// A sized surface whose own pure error leaves the prediction SE at its least precise run above
/// plan.bb.prediction_se_deg is run again (bb_2) with the replicates that error asks for, on the
/// same first seeds (the cache serves them): the noise where the surface is fitted can exceed the
/// noise pooled before it (a cohesive region scatters more). nullopt for an unsized surface, one
/// that is precise enough, one plan.max_runs allows no more replicates, or after bb_2.
std::optional<StagePlan> plan_more_surface_replicates(const CampaignSpec& spec, const PathDesign& path,
                                                      const SurfaceDesign& design, const SurfaceAnalysis& surface,
                                                      int attempt);
/// Fits the quadratic, runs the ANOVA and the diagnosis, and solves for the target.
Analysed<SurfaceAnalysis> analyse_surface(const CampaignSpec& spec, const Runs& runs, const SurfaceDesign& design);
/// After a failed verification: the quadratic refitted on the surface's runs and every
/// verification so far (each mean as its replicates), solved again for the target. A solution
/// verified on a noisy surface misses where that surface is wrong there; the refit moves the
/// target's level surface away from the miss, so the next attempt does not repeat it (a
/// sequential design: Myers, Montgomery & Anderson-Cook, Response Surface Methodology, 4th ed.,
/// Sec. 6.2, confirmation runs augment the data). The best solution at least the solver's
/// separation away from every point tried; nullopt when the surface kept no runs (stored before
/// they were kept), or the refit has no new solution in the design region.
std::optional<TargetSolution> refitted_solution(const CampaignSpec& spec, const SurfaceDesign& design,
                                                const SurfaceAnalysis& surface,
                                                const std::vector<SurfaceObservation>& verified);

// ---- verify ----
/// Verification of solution number `attempt` (1-based) of the surface analysis.
StagePlan plan_verification(const CampaignSpec& spec, const SurfaceAnalysis& surface, int attempt);
/// Verification attempt `attempt` of an explicit solution (one from refitted_solution).
StagePlan plan_verification(const CampaignSpec& spec, const TargetSolution& solution, int attempt);
Analysed<VerificationAnalysis> analyse_verification(const CampaignSpec& spec, const Runs& runs);

// ---- ds ----
/// What the validation starts from.
struct ValidationStart {
  ParameterSet parameters;  ///< the calibrated set (complete)
  Measurements measured;
  std::optional<SampleStats> aor;  ///< AoR of the set from a verification stage; none: ds runs it
};
/// True when the measurements allow a validation (>= 2 direct shear levels).
bool can_validate(const CampaignSpec& spec, const Measurements& measured);
StagePlan plan_shear_validation(const CampaignSpec& spec, const ValidationStart& start);
/// ds_2 (attempt 2, the only one): the ds stage's points again, the failing tests' on twice the
/// seeds, when the first round's residual is significant with a margin >= doe::kRecheckMargin
/// (analyses.hpp, ResidualRecheck); none otherwise.
std::optional<StagePlan> plan_residual_recheck(const CampaignSpec& spec, const ShearValidation& ds, int attempt);
Analysed<ShearValidation> analyse_shear_validation(const CampaignSpec& spec, const Runs& runs,
                                                   const ShearValidationDesign& design);

// ---- effects ----
/// Every candidate at its signature values on the ds stage's first plan.validate.effect_seeds seeds.
StagePlan plan_effects(const CampaignSpec& spec, const ShearValidation& ds);
/// After an effects stage that ended undetermined with a contender's signature too noisy, or
/// identified an effect whose signature is too noisy: the
/// same points as effects_<attempt> on the most seeds such a contender needs, capped by
/// plan.validate.max_effect_seeds and plan.max_runs (the first seeds the same: the cache serves
/// them). nullopt when no contender is too noisy or the caps allow no more seeds than `last` had.
std::optional<StagePlan> plan_more_effect_seeds(const CampaignSpec& spec, const ShearValidation& ds,
                                                const EffectsAnalysis& last, int attempt);
/// The evidence on every seed of `design` (doe weigh_evidence).
Analysed<EffectsAnalysis> analyse_effects(const CampaignSpec& spec, const Runs& runs, const ShearValidation& ds,
                                          const EffectsDesign& design);

// ---- recal ----
StagePlan plan_recalibration(const CampaignSpec& spec, const ShearValidation& ds, const EffectsAnalysis& effects);
Analysed<Recalibration> analyse_recalibration(const CampaignSpec& spec, const Runs& runs,
                                              const RecalibrationDesign& design, const ShearValidation& ds,
                                              const EffectsAnalysis& effects);

// ---- confirm ----
StagePlan plan_confirmation(const CampaignSpec& spec, const ShearValidation& ds, const Recalibration& recal);
Analysed<Confirmation> analyse_confirmation(const CampaignSpec& spec, const Runs& runs,
                                            const ConfirmationDesign& design, const ShearValidation& ds);

// ---- tillage ----
/// The request's conditions on `parameters` (the campaign result's set) with its replicate
/// seeds: point i is condition i, its test the tillage rig at that depth and speed.
StagePlan plan_tillage(const CampaignSpec& spec, const TillageRequest& request, const ParameterSet& parameters,
                       int attempt);
/// Each condition's stationary draft, vertical and lateral force over its seeds, and the draft's
/// linear trends in depth and speed (slope, se, p, 95 % interval). Never fails the campaign.
Analysed<TillageAnalysis> analyse_tillage(const Runs& runs, const TillageDesign& design);

// ---- results ----
/// The validation report from the stages that ran (none: null): residual before (and after),
/// the candidates' evidence, the added effect and its parameters.
nlohmann::json validation_report(const std::optional<ShearValidation>& ds,
                                 const std::optional<EffectsAnalysis>& effects,
                                 const std::optional<Recalibration>& recal, const std::optional<Confirmation>& confirm);
nlohmann::json validation_report(const CampaignHistory& history);

/// Why no solution passed verification and what to try (null if none was verified): the
/// verified means against the target band, the seed sd and screening noise seen, and changes to
/// the plan ({field, value, why}) sized from that noise.
nlohmann::json verification_diagnosis(const CampaignSpec& spec, const CampaignHistory& history);

/// The preset's AoR bias against the 1.5 mm particles (core aor_resolution_bias) as the report
/// states it, with a note when the campaign's rolling model or estimator was not measured.
nlohmann::json preset_bias(const CampaignSpec& spec);
/// The campaign's result document: the parameter set to use (the recalibrated one if the
/// validation added an effect and its confirmation passed every test, else the verified or
/// given one, with the recalibrated set beside it and `parameters_choice` saying why), the AoR
/// verification, the validation report, the preset's bias and the provenance.
nlohmann::json campaign_result(const store::CampaignRecord& campaign, const CampaignSpec& spec,
                               const CampaignHistory& history);

}  // namespace soilcal::service
