// The validation stages as pure functions of the spec and stored runs (no simulation): what
// they plan, and what they conclude from given responses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "service/pipeline/effect_catalogue.hpp"
#include "service/pipeline/stage_registry.hpp"
#include "service/pipeline/stages.hpp"

namespace soilcal::service {
namespace {
using nlohmann::json;

CampaignSpec spec_with(std::vector<std::string> candidates) {
  CampaignSpec s;
  s.preset = "quick";
  s.calibrated = {{"soil_soil_static_friction", 0.734}};
  s.validate.candidates = std::move(candidates);
  return s;
}

Measurements offset_measurements(double offset_kPa) {
  Measurements m;
  for (double s : {50.0, 100.0, 200.0, 300.0})
    m.direct_shear.push_back({s, {offset_kPa + 0.5 * s - 1, offset_kPa + 0.5 * s + 1}});
  m.aor_deg = {40, 41, 42, 43, 44};  // enough specimens to agree within 3 deg (sd 1.6, interval +- 1.5)
  return m;
}

// Stored runs for a plan, with responses from `tau(params, sigma)` (shear) and `aor(params)`.
template <class Tau, class Aor>
std::vector<store::RunRecord> runs_of(const StagePlan& plan, Tau tau, Aor aor, const std::string& fail_at_kPa = "") {
  std::vector<store::RunRecord> runs;
  int id = 1;
  for (std::size_t i = 0; i < plan.points.size(); ++i) {
    const auto& p = plan.points[i];
    const json test = json::parse(p.test_json), params = json::parse(p.params_json);
    for (std::size_t r = 0; r < p.replicate_seeds.size(); ++r) {
      store::RunRecord run;
      run.id = id++;
      run.point_index = static_cast<int>(i);
      run.replicate = static_cast<int>(r);
      run.seed = p.replicate_seeds[r];
      run.coded_json = p.coded_json;
      run.params_json = p.params_json;
      run.test_json = p.test_json;
      const bool shear = test["rig"] == "shear";
      if (shear && !fail_at_kPa.empty() &&
          std::to_string(static_cast<int>(test["normal_stress_kPa"].get<double>())) == fail_at_kPa) {
        run.status = "failed";
        run.error = "particle 3 at t = 0.3 s: overlap 0.0009 m exceeds max_overlap_fraction = 0.5 of its radius";
      } else {
        run.status = "done";
        run.response =
            shear ? tau(params, test["normal_stress_kPa"].get<double>()) + (r == 0 ? -0.5 : 0.5) : aor(params);
      }
      runs.push_back(run);
    }
  }
  return runs;
}

double bonds_cohesion(const json& p) {
  const double s = p.value("bonds_enabled", 0.0) > 0.5 ? p["bond_critical_normal_stress_Pa"].get<double>() : 0.0;
  return 30.0 * s / (s + 1e5);
}

TEST(ValidationStages, DsPlansEveryMeasuredStressWithItsOwnTestAndSeeds) {
  const CampaignSpec spec = spec_with({"bonds"});
  const json base = parameter_set(spec, spec.calibrated);
  const StagePlan plan = plan_shear_validation(spec, {base, offset_measurements(0), std::nullopt});
  ASSERT_EQ(plan.points.size(), 5u);  // 4 stresses + the AoR of the given set
  EXPECT_EQ(json::parse(plan.points[0].test_json), (json{{"rig", "shear"},
                                                         {"preset", "quick"},
                                                         {"gamma_exponent", 2.0},
                                                         {"rolling", "epsd"},
                                                         {"normal_stress_kPa", 50.0}}));
  // the preset's exponent is in every test: a run of a preset before its K changed is no twin
  EXPECT_EQ(json::parse(plan.points[4].test_json)["gamma_exponent"], 2.0);
  EXPECT_EQ(json::parse(plan.points[4].test_json)["rig"], "aor");
  EXPECT_EQ(plan.points[0].replicate_seeds.size(), 2u);
  EXPECT_NE(plan.points[0].replicate_seeds[0], plan.points[1].replicate_seeds[0]);
  EXPECT_EQ(plan.design["aor_target"]["mean"].get<double>(), 42.0);
}

TEST(ValidationStages, AnOffsetIsSignificantAndTracedToBonds) {
  const CampaignSpec spec = spec_with({"sliding_friction", "bonds"});
  const json base = parameter_set(spec, spec.calibrated);
  const StagePlan ds = plan_shear_validation(spec, {base, offset_measurements(20.0), std::nullopt});
  // The "engine": tau = 0.5 sigma + bond cohesion + friction turning the slope.
  auto tau = [](const json& p, double s) {
    return bonds_cohesion(p) + (0.5 + 0.2 * (p["soil_soil_static_friction"].get<double>() - 0.734)) * s;
  };
  auto aor = [](const json&) { return 42.0; };
  const auto a = analyse_shear_validation(spec, runs_of(ds, tau, aor), ds.design.get<ShearValidationDesign>());
  ASSERT_FALSE(a.failed) << a.message;
  EXPECT_TRUE(a.analysis->significant);
  EXPECT_NEAR(a.analysis->before.cohesion_offset_kPa, 20.0, 1.0);

  EXPECT_EQ(a.analysis->residual.failed_tests, std::vector<std::string>{"direct_shear"});

  const StagePlan effects = plan_effects(spec, *a.analysis);
  const auto e = analyse_effects(spec, runs_of(effects, tau, aor), *a.analysis, effects.design.get<EffectsDesign>());
  ASSERT_FALSE(e.failed) << e.message;
  EXPECT_EQ(e.analysis->outcome, doe::EvidenceOutcome::identified) << e.message;
  EXPECT_EQ(e.analysis->chosen.value_or(""), "bonds") << json(*e.analysis).dump(2);
  // Identified on one seed, but the signature's noise (no seed sd yet: the measured sd stands in)
  // is too large to pin the value: weighed again on more seeds before the recalibration.
  ASSERT_TRUE(e.analysis->too_noisy.count("bonds"));
  const auto again = plan_more_effect_seeds(spec, *a.analysis, *e.analysis, 2);
  ASSERT_TRUE(again);
  EXPECT_NE(again->design.get<EffectsDesign>().seeds.reason.find("identified on 1"), std::string::npos);
  // The evidence the page shows: criterion, intervals, bound flag and signature precision.
  const json& best = e.analysis->evidence.at("candidates").at(0);
  EXPECT_EQ(best["name"], "bonds");
  EXPECT_GT(best["gain_over_base"].get<double>(), 10.0);
  EXPECT_GT(e.analysis->evidence["candidates"][1]["delta_aicc"].get<double>(), 6.0);
  EXPECT_GT(best["explained_interval"][0].get<double>(), 0.8);
  EXPECT_FALSE(best["at_bound"].get<bool>());
  EXPECT_GT(best["precision"]["worst_ratio"].get<double>(), 0.0);
  EXPECT_EQ(e.analysis->evidence["observables"].size(), 5u);  // 4 normal stresses and the AoR
  // truth: 30 s / (s + 1e5) = 20 at s = 2e5; the signature is piecewise linear between probes
  EXPECT_NEAR(e.analysis->chosen_value.value(), 2e5, 0.35 * 2e5);

  const StagePlan recal = plan_recalibration(spec, *a.analysis, *e.analysis);
  for (const auto& pt : recal.points)  // the seeds the evidence was weighed on
    EXPECT_EQ(pt.replicate_seeds.size(), static_cast<std::size_t>(e.analysis->seeds.seeds));
  const auto rc = analyse_recalibration(spec, runs_of(recal, tau, aor), recal.design.get<RecalibrationDesign>(),
                                        *a.analysis, *e.analysis);
  ASSERT_FALSE(rc.failed) << rc.message;
  EXPECT_NEAR(rc.analysis->value, 2e5, 0.1 * 2e5);  // the quadratic refines it
  // with its profile interval and the seeds' scatter its curves were weighed by (none here: one
  // seed a value), kept through the stored JSON; a stage stored before them reads without
  const doe::ValueInterval& vi = rc.analysis->value_interval;
  EXPECT_LT(vi.low, rc.analysis->value);
  EXPECT_GT(vi.high, rc.analysis->value);
  EXPECT_EQ(rc.analysis->misfit_df, 4);
  ASSERT_EQ(rc.analysis->shear_point_variance.size(), 4u);
  EXPECT_EQ(rc.analysis->aor_point_variance.df > 0, e.analysis->seeds.seeds > 1);  // one seed: no pure error
  json stored = *rc.analysis;
  EXPECT_DOUBLE_EQ(stored.get<Recalibration>().value_interval.high, vi.high);
  for (const char* key : {"value_interval", "misfit_df", "misfit_p", "shear_point_noise_kPa", "aor_point_noise_deg"})
    stored.erase(key);
  EXPECT_EQ(stored.get<Recalibration>().value_interval.high, 0.0);
  EXPECT_EQ(rc.analysis->parameters["bonds_enabled"].get<double>(), 1.0);

  const StagePlan confirm = plan_confirmation(spec, *a.analysis, *rc.analysis);
  // Seeds after: the simulated mean's variance at most half the measured one's, the simulated sd
  // taken as at least the measured: 2 x 5 AoR specimens = 10 seeds, 2 x 2 = 4 per normal stress
  // (the fake engine has no seed scatter); 20 (the cap) when the AoR seeds scatter twice as much
  // as the specimens, 2 x 5 x 1.2^2 = 15 at 1.2x.
  EXPECT_EQ(confirm.points.back().replicate_seeds.size(), 10u);
  EXPECT_EQ(confirm.points.front().replicate_seeds.size(), 4u);
  for (const auto& [ratio, seeds] : std::vector<std::pair<double, std::size_t>>{{2.0, 20}, {1.2, 15}}) {
    ShearValidation noisy = *a.analysis;
    noisy.design.aor_base->sd = ratio * noisy.design.aor_target.sd;
    EXPECT_EQ(plan_confirmation(spec, noisy, *rc.analysis).points.back().replicate_seeds.size(), seeds) << ratio;
  }
  const auto cf =
      analyse_confirmation(spec, runs_of(confirm, tau, aor), confirm.design.get<ConfirmationDesign>(), *a.analysis);
  ASSERT_FALSE(cf.failed) << cf.message;
  const json report = validation_report(a.analysis, e.analysis, rc.analysis, cf.analysis);
  EXPECT_GT(report["direct_shear_rmse_ratio"].get<double>(), 3.0);
  // the noise floor: the levels' standard errors, so above 0 with replicates on both sides
  const double floor = report["after"]["direct_shear"]["rmse_floor_kPa"].get<double>();
  EXPECT_GT(floor, 0.0);
  EXPECT_DOUBLE_EQ(report["direct_shear_rmse_ratio_at_floor"].get<double>(),
                   report["before"]["direct_shear"]["rmse_kPa"].get<double>() / floor);
  EXPECT_EQ(report["added_effect"]["name"], "bonds");
  EXPECT_DOUBLE_EQ(report["added_effect"]["value_interval"]["low"].get<double>(), vi.low);
  EXPECT_EQ(report["added_effect"]["misfit"]["df"], 4);
  EXPECT_TRUE(report["after"]["angle_of_repose"]["within_measured_sd"].get<bool>());
  EXPECT_EQ(report["outcome"], "identified");
  EXPECT_TRUE(report["validated"].get<bool>()) << report["after"]["residual"].dump(2);
  EXPECT_EQ(report["attribution"]["chosen"], "bonds");

  // The campaign's result uses the recalibrated set because its confirmation passed; a
  // confirmation that fails (an engine without the bonds' cohesion) keeps the verified set and
  // says the choice is undetermined (issue 16).
  auto record = [](StageKind kind, const json& analysis) {
    store::StageRecord r;
    r.name = stage_name(kind);
    r.state = store::to_string(store::StageState::done);
    r.analysis_json = analysis.dump();
    return r;
  };
  auto result_with = [&](const Confirmation& c) {
    return campaign_result(
        store::CampaignRecord{}, spec,
        CampaignHistory(
            {record(StageKind::shear_validation, json(*a.analysis)), record(StageKind::effects, json(*e.analysis)),
             record(StageKind::recalibration, json(*rc.analysis)), record(StageKind::confirmation, json(c))}));
  };
  const json applied = result_with(*cf.analysis);
  EXPECT_EQ(applied["parameters"], cf.analysis->parameters);
  EXPECT_FALSE(applied.contains("parameters_choice"));
  auto no_bonds = [](const json&, double s) { return 0.5 * s; };
  const auto failed = analyse_confirmation(spec, runs_of(confirm, no_bonds, aor),
                                           confirm.design.get<ConfirmationDesign>(), *a.analysis);
  ASSERT_FALSE(failed.failed) << failed.message;
  ASSERT_TRUE(failed.analysis->residual.significant);
  const json kept = result_with(*failed.analysis);
  EXPECT_EQ(kept["parameters"], base);
  EXPECT_EQ(kept["recalibrated_parameters"], failed.analysis->parameters);
  EXPECT_NE(kept["parameters_choice"].get<std::string>().find("undetermined"), std::string::npos);
}

// Shear agrees, the AoR does not: the ds stage fails the AoR test and names it, and the report
// does not call the set validated (issue 16: a wrong AoR reported as validated).
// The given set's AoR seeds grow with the measured specimens (Welch's size,
// doe::simulated_seeds_for); a verification's AoR with too few seeds is run again.
TEST(ValidationStages, DsRunsEnoughAorSeedsForTheSpecimensMeasured) {
  const CampaignSpec spec = spec_with({"bonds"});
  const json base = parameter_set(spec, spec.calibrated);
  Measurements m = offset_measurements(0);
  m.aor_deg = {40, 41, 42, 43, 44, 40, 41, 42, 43, 44};
  const StagePlan plan = plan_shear_validation(spec, {base, m, std::nullopt});
  ASSERT_EQ(plan.points.size(), 5u);
  EXPECT_EQ(plan.points[4].replicate_seeds.size(), 5u);
  const SampleStats verified{44.0, 1.0, 3, {}};
  EXPECT_EQ(plan_shear_validation(spec, {base, m, verified}).points.size(), 5u);  // 3 seeds: too few
  const SampleStats verified_5{44.0, 1.0, 5, {}};
  EXPECT_EQ(plan_shear_validation(spec, {base, m, verified_5}).points.size(), 4u);  // served by it
  m.aor_deg = {40, 41, 42};
  EXPECT_EQ(plan_shear_validation(spec, {base, m, std::nullopt}).points[4].replicate_seeds.size(),
            static_cast<std::size_t>(spec.validate.aor_replicates));
}

TEST(ValidationStages, AWrongAorIsASignificantResidualNamedByItsTest) {
  const CampaignSpec spec = spec_with({"bonds"});
  Measurements m = offset_measurements(0.0);
  m.aor_deg = {50, 51, 52};
  const StagePlan ds = plan_shear_validation(spec, {parameter_set(spec, spec.calibrated), m, std::nullopt});
  const auto a =
      analyse_shear_validation(spec,
                               runs_of(
                                   ds, [](const json&, double s) { return 0.5 * s; }, [](const json&) { return 42.0; }),
                               ds.design.get<ShearValidationDesign>());
  ASSERT_FALSE(a.failed) << a.message;
  EXPECT_FALSE(a.analysis->before.significant);  // the envelope alone sees nothing
  EXPECT_TRUE(a.analysis->significant);
  EXPECT_EQ(a.analysis->residual.failed_tests, std::vector<std::string>{"aor"});
  EXPECT_NE(a.message.find("aor p = "), std::string::npos) << a.message;
  const json report = validation_report(a.analysis, std::nullopt, std::nullopt, std::nullopt);
  EXPECT_FALSE(report["validated"].get<bool>());
  EXPECT_EQ(report["failed_tests"], json::array({"aor"}));
  // Bonds leave the heap alone: unexplained, and no round of more seeds even if their signature
  // were noisy (unexplained already allows every candidate its signature's noise).
  const StagePlan effects = plan_effects(spec, *a.analysis);
  const auto e = analyse_effects(spec,
                                 runs_of(
                                     effects, [](const json& p, double s) { return bonds_cohesion(p) + 0.5 * s; },
                                     [](const json&) { return 42.0; }),
                                 *a.analysis, effects.design.get<EffectsDesign>());
  ASSERT_FALSE(e.failed) << e.message;
  ASSERT_EQ(e.analysis->outcome, doe::EvidenceOutcome::unexplained) << e.message;
  EffectsAnalysis noisy = *e.analysis;
  noisy.too_noisy = {{"bonds", 20}};
  EXPECT_FALSE(plan_more_effect_seeds(spec, *a.analysis, noisy, 2));
}

// Two candidates that shift the envelope alike: undetermined, both named, none recalibrated.
TEST(ValidationStages, TwoCandidatesThatExplainAlikeAreUndetermined) {
  const CampaignSpec spec = spec_with({"bonds", "surface_energy"});
  const StagePlan ds =
      plan_shear_validation(spec, {parameter_set(spec, spec.calibrated), offset_measurements(20.0), std::nullopt});
  auto tau = [](const json& p, double s) {
    return 0.5 * s + bonds_cohesion(p) + 40.0 * (p["jkr_surface_energy_J_m2"].get<double>() - 0.33);
  };
  auto aor = [](const json&) { return 42.0; };
  const auto a = analyse_shear_validation(spec, runs_of(ds, tau, aor), ds.design.get<ShearValidationDesign>());
  ASSERT_FALSE(a.failed) << a.message;
  const StagePlan effects = plan_effects(spec, *a.analysis);
  const auto e = analyse_effects(spec, runs_of(effects, tau, aor), *a.analysis, effects.design.get<EffectsDesign>());
  ASSERT_FALSE(e.failed) << e.message;
  EXPECT_EQ(e.analysis->outcome, doe::EvidenceOutcome::undetermined) << e.analysis->evidence.dump(2);
  EXPECT_EQ(std::set<std::string>(e.analysis->contenders.begin(), e.analysis->contenders.end()),
            (std::set<std::string>{"bonds", "surface_energy"}));
  EXPECT_FALSE(e.analysis->chosen);  // only an identified effect goes on to the recalibration
  EXPECT_EQ(e.analysis->evidence["separations"].size(), 1u);
  const json report = validation_report(a.analysis, e.analysis, std::nullopt, std::nullopt);
  EXPECT_EQ(report["outcome"], "undetermined");
  EXPECT_FALSE(report["validated"].get<bool>());
  EXPECT_TRUE(report["added_effect"].is_null());
}

// A seed effect: every shear run on a level's first seed reads `seed_effect_kPa` high, on its
// second as much low, whatever the parameters (common random numbers, as in the rigs). The ds
// stage's two seeds average it out. At 5.5 kPa one seed per signature value leaves bonds and
// sliding friction undetermined and two seed-paired ones identify bonds (at 4 kPa one seed
// identifies them, at 7 sliding friction no longer explains part of the residual).
template <class Tau, class Aor>
std::vector<store::RunRecord> noisy_runs_of(const StagePlan& plan, Tau tau, Aor aor, double seed_effect_kPa = 5.5) {
  auto runs = runs_of(plan, tau, aor);
  for (auto& r : runs)
    if (json::parse(r.test_json)["rig"] == "shear")
      *r.response += r.replicate == 0 ? seed_effect_kPa : -seed_effect_kPa;
  return runs;
}

store::StageRecord stage_record(StageId id, const json& design, const json& analysis) {
  store::StageRecord r;
  r.name = stage_name(id);
  r.state = store::to_string(store::StageState::done);
  r.design_json = design.dump();
  r.analysis_json = analysis.dump();
  return r;
}

// The next stage as the orchestrator asks for it: the row of `stage`'s kind, the history so far.
NextStage next_after(const CampaignSpec& spec, const std::vector<store::StageRecord>& stages, const Runs& runs) {
  const CampaignHistory history(stages);
  const StageContext c{spec, history, stages.back(), runs, [] { return Measurements{}; }};
  return stage_definition(stages.back()).next(c);
}

// The AoR runs of a plan read `by_seed[replicate]`: a seed draw, whatever the parameters.
void aor_by_seed(std::vector<store::RunRecord>& runs, const std::vector<double>& by_seed) {
  for (auto& r : runs)
    if (json::parse(r.test_json)["rig"] == "aor") r.response = by_seed.at(static_cast<std::size_t>(r.replicate));
}

// Five AoR seeds that read low by chance against ten specimens (p ~ 0.008, a third of the AoR
// test's threshold): ds_2 runs the AoR on ten seeds, the first five the ds stage's, and on all
// ten the residual is gone, so the loop ends with nothing to add. A wrong AoR is far below the
// threshold and goes on to the effects at once.
TEST(ValidationStages, AResidualNearItsThresholdIsReCheckedOnMoreSeeds) {
  const CampaignSpec spec = spec_with({"bonds"});
  Measurements m = offset_measurements(0);
  m.aor_deg = {40, 41, 42, 43, 44, 40, 41, 42, 43, 44};
  const StagePlan ds = plan_shear_validation(spec, {parameter_set(spec, spec.calibrated), m, std::nullopt});
  auto tau = [](const json&, double s) { return 0.5 * s; };
  auto aor = [](const json&) { return 42.0; };
  const std::vector<double> seeds_deg{39.5, 40.5, 40.0, 41.0, 40.5, 42.0, 43.0, 41.5, 42.5, 42.0};
  auto runs = runs_of(ds, tau, aor);
  aor_by_seed(runs, seeds_deg);
  const auto a = analyse_shear_validation(spec, runs, ds.design.get<ShearValidationDesign>());
  ASSERT_FALSE(a.failed) << a.message;
  ASSERT_TRUE(a.analysis->significant) << a.message;
  const double margin = doe::significance_margin(a.analysis->residual);
  EXPECT_GT(margin, doe::kRecheckMargin);
  EXPECT_LT(margin, 1.0);

  const auto ds_record = stage_record(ds.id, ds.design, *a.analysis);
  const NextStage next = next_after(spec, {ds_record}, runs);
  ASSERT_TRUE(next.plan);
  EXPECT_EQ(stage_name(next.plan->id), "ds_2");
  ASSERT_TRUE(next.event);
  EXPECT_NE(next.event->find("aor"), std::string::npos) << *next.event;
  const auto design = next.plan->design.get<ShearValidationDesign>();
  ASSERT_TRUE(design.recheck);
  EXPECT_EQ(design.recheck->tests, std::vector<std::string>{"aor"});
  ASSERT_EQ(next.plan->points.size(), ds.points.size());
  const auto& first_aor = ds.points.back().replicate_seeds;
  const auto& more_aor = next.plan->points.back().replicate_seeds;
  ASSERT_EQ(more_aor.size(), 2 * first_aor.size());
  EXPECT_TRUE(std::equal(first_aor.begin(), first_aor.end(), more_aor.begin()));  // the cache serves them
  EXPECT_EQ(next.plan->points[0].replicate_seeds, ds.points[0].replicate_seeds);  // shear agreed: as before

  auto runs_2 = runs_of(*next.plan, tau, aor);
  aor_by_seed(runs_2, seeds_deg);
  const auto a2 = analyse_shear_validation(spec, runs_2, design);
  ASSERT_FALSE(a2.failed) << a2.message;
  EXPECT_FALSE(a2.analysis->significant) << a2.message;
  EXPECT_EQ(a2.analysis->aor_base().n, 10);
  EXPECT_NE(a2.message.find("re-checked on more seeds"), std::string::npos) << a2.message;
  const auto ds2_record = stage_record(next.plan->id, next.plan->design, *a2.analysis);
  EXPECT_FALSE(next_after(spec, {ds_record, ds2_record}, runs_2).plan);  // nothing to add
  EXPECT_FALSE(plan_residual_recheck(spec, *a2.analysis, 3));            // one re-check at most
  const json report = validation_report(a2.analysis, std::nullopt, std::nullopt, std::nullopt);
  EXPECT_EQ(report["outcome"], "nothing_to_add");
  EXPECT_TRUE(report["residual_recheck"].is_object()) << report.dump(2);

  // A heap 8 deg off: p ~ 1e-10, taken as it is.
  auto wrong = runs_of(ds, tau, [](const json&) { return 34.0; });
  aor_by_seed(wrong, {33.5, 34.5, 34.0, 33.0, 35.0});
  const auto w = analyse_shear_validation(spec, wrong, ds.design.get<ShearValidationDesign>());
  ASSERT_TRUE(w.analysis && w.analysis->significant);
  EXPECT_FALSE(plan_residual_recheck(spec, *w.analysis, 2));
}

TEST(ValidationStages, AnUndeterminedOutcomeOnNoisySignaturesIsWeighedAgainOnMoreSeeds) {
  const CampaignSpec spec = spec_with({"sliding_friction", "bonds"});
  const StagePlan ds_plan =
      plan_shear_validation(spec, {parameter_set(spec, spec.calibrated), offset_measurements(20.0), std::nullopt});
  auto tau = [](const json& p, double s) {
    return bonds_cohesion(p) + (0.5 + 0.2 * (p["soil_soil_static_friction"].get<double>() - 0.734)) * s;
  };
  auto aor = [](const json&) { return 42.0; };
  const auto ds_a =
      analyse_shear_validation(spec, noisy_runs_of(ds_plan, tau, aor), ds_plan.design.get<ShearValidationDesign>());
  ASSERT_FALSE(ds_a.failed) << ds_a.message;
  ASSERT_TRUE(ds_a.analysis->significant);
  const ShearValidation& ds = *ds_a.analysis;

  const StagePlan first = plan_effects(spec, ds);
  const Runs first_runs = noisy_runs_of(first, tau, aor);
  const auto e1 = analyse_effects(spec, first_runs, ds, first.design.get<EffectsDesign>());
  ASSERT_FALSE(e1.failed) << e1.message;
  ASSERT_EQ(e1.analysis->outcome, doe::EvidenceOutcome::undetermined) << e1.message;
  EXPECT_EQ(e1.analysis->seeds.seeds, 1);
  EXPECT_NE(e1.message.find("plan.validate.effect_seeds"), std::string::npos) << e1.message;
  int needed = 0;  // the most seeds a contender's signature asks for
  for (const auto& name : e1.analysis->contenders)
    if (e1.analysis->too_noisy.count(name)) needed = std::max(needed, e1.analysis->too_noisy.at(name));
  ASSERT_GT(needed, 2) << json(*e1.analysis).dump(1);

  // effects_2: the same points on 2 seeds (the default cap), the first the same as before, so
  // the cache (parameters, test, seed) serves every first-round run.
  const std::vector<store::StageRecord> after_first{
      stage_record(StageId{StageKind::shear_validation}, ds_plan.design, json(ds)),
      stage_record(first.id, first.design, json(*e1.analysis))};
  const NextStage next = next_after(spec, after_first, first_runs);
  ASSERT_TRUE(next.plan);
  const StagePlan& second = *next.plan;
  EXPECT_EQ(stage_name(second.id), "effects_2");
  ASSERT_EQ(second.points.size(), first.points.size());
  for (std::size_t i = 0; i < first.points.size(); ++i) {
    EXPECT_EQ(second.points[i].params_json, first.points[i].params_json);
    EXPECT_EQ(second.points[i].test_json, first.points[i].test_json);
    ASSERT_EQ(second.points[i].replicate_seeds.size(), 2u);
    EXPECT_EQ(second.points[i].replicate_seeds[0], first.points[i].replicate_seeds[0]);
    EXPECT_NE(second.points[i].replicate_seeds[1], first.points[i].replicate_seeds[0]);
  }
  const auto design2 = second.design.get<EffectsDesign>();
  EXPECT_EQ(design2.seeds.seeds, 2);
  EXPECT_NE(design2.seeds.reason.find("plan.validate.max_effect_seeds = 2"), std::string::npos) << design2.seeds.reason;
  EXPECT_NE(design2.seeds.reason.find(std::to_string(needed) + " seeds needed"), std::string::npos)
      << design2.seeds.reason;

  // Weighed again on both seeds: seed-paired signatures, bonds identified.
  const Runs second_runs = noisy_runs_of(second, tau, aor);
  const auto e2 = analyse_effects(spec, second_runs, ds, design2);
  ASSERT_FALSE(e2.failed) << e2.message;
  EXPECT_EQ(e2.analysis->seeds.seeds, 2);
  EXPECT_NE(e2.message.find("2 seeds per value"), std::string::npos) << e2.message;
  ASSERT_EQ(e2.analysis->outcome, doe::EvidenceOutcome::identified) << e2.message;
  EXPECT_EQ(e2.analysis->chosen.value_or(""), "bonds");

  // Identified: no further round, the recalibration follows and reads effects_2's analysis. The
  // first round is stored as if its bonds runs had failed (skipped, no signature), so a
  // recalibration that read it could not fit.
  EffectsAnalysis stale = *e1.analysis;
  stale.signatures.clear();
  stale.skipped = {"sliding_friction", "bonds"};
  std::vector<store::StageRecord> stages{after_first[0], stage_record(first.id, first.design, json(stale)),
                                         stage_record(second.id, second.design, json(*e2.analysis))};
  EXPECT_FALSE(plan_more_effect_seeds(spec, ds, *e2.analysis, 3));
  const NextStage recal = next_after(spec, stages, second_runs);
  ASSERT_TRUE(recal.plan);
  EXPECT_EQ(recal.plan->id.kind, StageKind::recalibration);
  const CampaignHistory history(stages);
  EXPECT_EQ(history.analysis<EffectsAnalysis>(StageKind::effects).seeds.seeds, 2);
  stages.push_back(stage_record(recal.plan->id, recal.plan->design, json()));
  const Runs recal_runs = noisy_runs_of(*recal.plan, tau, aor);
  const CampaignHistory with_recal(stages);
  const StageContext rc{spec, with_recal, stages.back(), recal_runs, [] { return Measurements{}; }};
  const StageAnalysis fitted = stage_definition(StageKind::recalibration).analyse(rc);
  ASSERT_FALSE(fitted.failed) << fitted.message;
  EXPECT_EQ(fitted.analysis.at("candidate"), "bonds");
  const json report = validation_report(history);
  EXPECT_EQ(report["outcome"], "identified");
  EXPECT_EQ(report["attribution"]["seeds"]["seeds"], 2);
}

// Candidates alike in every test stay undetermined on any number of seeds: the loop asks for
// more only up to the cap (and plan.max_runs), and not when no contender is too noisy.
TEST(ValidationStages, NoFurtherEffectSeedsAtTheCapOrWithoutANoisyContender) {
  const CampaignSpec spec = spec_with({"bonds", "surface_energy"});
  const StagePlan ds_plan =
      plan_shear_validation(spec, {parameter_set(spec, spec.calibrated), offset_measurements(20.0), std::nullopt});
  auto tau = [](const json& p, double s) {
    return 0.5 * s + bonds_cohesion(p) + 40.0 * (p["jkr_surface_energy_J_m2"].get<double>() - 0.33);
  };
  auto aor = [](const json&) { return 42.0; };
  const auto ds =
      analyse_shear_validation(spec, noisy_runs_of(ds_plan, tau, aor), ds_plan.design.get<ShearValidationDesign>());
  ASSERT_FALSE(ds.failed) << ds.message;
  const StagePlan first = plan_effects(spec, *ds.analysis);
  const auto e = analyse_effects(spec, noisy_runs_of(first, tau, aor), *ds.analysis, first.design.get<EffectsDesign>());
  ASSERT_FALSE(e.failed) << e.message;
  ASSERT_EQ(e.analysis->outcome, doe::EvidenceOutcome::undetermined) << e.message;
  int needed = 0;
  for (const auto& name : e.analysis->contenders)
    if (e.analysis->too_noisy.count(name)) needed = std::max(needed, e.analysis->too_noisy.at(name));
  ASSERT_GT(needed, 3) << e.message;

  const auto second = plan_more_effect_seeds(spec, *ds.analysis, *e.analysis, 2);
  ASSERT_TRUE(second);
  const auto e2 =
      analyse_effects(spec, noisy_runs_of(*second, tau, aor), *ds.analysis, second->design.get<EffectsDesign>());
  ASSERT_FALSE(e2.failed) << e2.message;
  ASSERT_EQ(e2.analysis->outcome, doe::EvidenceOutcome::undetermined) << e2.message;
  // seed-paired, the signatures are sharp: more seeds would not separate them
  for (const auto& name : e2.analysis->contenders) EXPECT_FALSE(e2.analysis->too_noisy.count(name)) << name;
  CampaignSpec wide = spec;
  wide.validate.max_effect_seeds = 10;
  EXPECT_FALSE(plan_more_effect_seeds(wide, *ds.analysis, *e2.analysis, 3));
  EffectsAnalysis still_noisy = *e2.analysis;  // were they still too noisy, the cap of 2 stops
  still_noisy.too_noisy = e.analysis->too_noisy;
  EXPECT_FALSE(plan_more_effect_seeds(spec, *ds.analysis, still_noisy, 3));

  CampaignSpec off = spec;  // the follow-up switched off
  off.validate.max_effect_seeds = 1;
  EXPECT_FALSE(plan_more_effect_seeds(off, *ds.analysis, *e.analysis, 2));
  EffectsAnalysis quiet = *e.analysis;  // undetermined, but no contender's signature too noisy
  quiet.too_noisy.clear();
  EXPECT_FALSE(plan_more_effect_seeds(spec, *ds.analysis, quiet, 2));

  // A higher cap: as many as the noisiest contender asks for, up to plan.max_runs; a third round
  // keeps the second's seeds first.
  const auto third = plan_more_effect_seeds(wide, *ds.analysis, still_noisy, 3);
  ASSERT_TRUE(third);
  EXPECT_EQ(stage_name(third->id), "effects_3");
  const int third_seeds = third->design.get<EffectsDesign>().seeds.seeds;
  EXPECT_GT(third_seeds, 2);
  EXPECT_LE(third_seeds, 10);
  for (std::size_t i = 0; i < third->points.size(); ++i) {
    ASSERT_EQ(third->points[i].replicate_seeds.size(), static_cast<std::size_t>(third_seeds));
    EXPECT_EQ(std::vector<std::int64_t>(third->points[i].replicate_seeds.begin(),
                                        third->points[i].replicate_seeds.begin() + 2),
              second->points[i].replicate_seeds);
  }
  EXPECT_EQ(plan_more_effect_seeds(wide, *ds.analysis, *e.analysis, 2)->design.get<EffectsDesign>().seeds.seeds,
            std::min(needed, 10));
  wide.max_runs = 3 * static_cast<int>(first.points.size()) + 1;
  const auto capped = plan_more_effect_seeds(wide, *ds.analysis, *e.analysis, 2);
  ASSERT_TRUE(capped);
  const EffectSeeds s = capped->design.get<EffectsDesign>().seeds;
  EXPECT_EQ(s.seeds, 3);
  EXPECT_NE(s.reason.find("plan.max_runs"), std::string::npos) << s.reason;
  wide.max_runs = static_cast<int>(first.points.size());  // room for one seed: no more than before
  EXPECT_FALSE(plan_more_effect_seeds(wide, *ds.analysis, *e.analysis, 2));
}

// The ds stage on an engine that matches the measured envelope (tau = 0.5 sigma, AoR 42 deg).
Analysed<ShearValidation> matching_validation(const CampaignSpec& spec, const Measurements& measured) {
  const StagePlan ds = plan_shear_validation(spec, {parameter_set(spec, spec.calibrated), measured, std::nullopt});
  return analyse_shear_validation(
      spec,
      runs_of(
          ds, [](const json&, double s) { return 0.5 * s; }, [](const json&) { return 42.0; }),
      ds.design.get<ShearValidationDesign>());
}

TEST(ValidationStages, NoResidualAddsNothing) {
  const CampaignSpec spec = spec_with({"bonds"});
  const auto a = matching_validation(spec, offset_measurements(0.0));
  ASSERT_FALSE(a.failed);
  EXPECT_FALSE(a.analysis->significant);
  const json report = validation_report(a.analysis, std::nullopt, std::nullopt, std::nullopt);
  EXPECT_TRUE(report["added_effect"].is_null());
  EXPECT_EQ(report["outcome"], "nothing_to_add");
  EXPECT_TRUE(report["validated"].get<bool>());
}

// Not significant is not validated (issue 16): an AoR 30 deg off on three scattered specimens
// passes the residual check (p ~ 0.07) but is nowhere near agreeing within 3 deg.
TEST(ValidationStages, AResidualTheDataCannotSeeLeavesTheAgreementUndetermined) {
  const CampaignSpec spec = spec_with({"bonds"});
  Measurements m = offset_measurements(0.0);
  m.aor_deg = {52, 72, 92};
  const auto a = matching_validation(spec, m);
  ASSERT_FALSE(a.failed);
  ASSERT_FALSE(a.analysis->significant) << a.analysis->residual.observables.back().p;
  const json report = validation_report(a.analysis, std::nullopt, std::nullopt, std::nullopt);
  EXPECT_EQ(report["outcome"], "nothing_to_add");
  EXPECT_FALSE(report["validated"].get<bool>());
  EXPECT_EQ(report["agreement"]["verdict"], "undetermined");
  EXPECT_EQ(report["agreement"]["tests"][0]["verdict"], "agrees");  // the shear envelope
  const std::string why = report["agreement_summary"];
  EXPECT_NE(why.find("aor undetermined"), std::string::npos) << why;
  EXPECT_NE(why.find("beyond"), std::string::npos) << why;
  EXPECT_NE(a.message.find("aor undetermined"), std::string::npos) << a.message;
}

// The recalibration's design keeps the evidence's value (a hidden friction of 0.1 attributed at
// 0.108 was once designed around 0.145 and recalibrated to 0.05), stays inside the candidate's
// range, and runs the seeds the evidence was weighed on.
TEST(ValidationStages, TheRecalibrationDesignKeepsTheAttributedValueInsideTheRange) {
  const CampaignSpec spec = spec_with({"sliding_friction", "bonds"});
  const auto a = matching_validation(spec, offset_measurements(0.0));
  ASSERT_FALSE(a.failed);
  for (const auto& [name, value, lower, upper] :
       std::vector<std::tuple<std::string, double, double, double>>{{"sliding_friction", 0.108, 0.05, 1.0},
                                                                    {"sliding_friction", 0.05, 0.05, 1.0},
                                                                    {"sliding_friction", 1.0, 0.05, 1.0},
                                                                    {"sliding_friction", 0.5, 0.05, 1.0}}) {
    SCOPED_TRACE(name + " at " + std::to_string(value));
    EffectsAnalysis e;
    e.outcome = doe::EvidenceOutcome::identified;
    e.chosen = name;
    e.chosen_value = value;
    e.seeds = {2, "2 seeds per value"};
    const StagePlan recal = plan_recalibration(spec, *a.analysis, e);
    const auto values = recal.design.get<RecalibrationDesign>().values;
    ASSERT_GE(values.size(), 3u);
    EXPECT_TRUE(std::any_of(values.begin(), values.end(), [&](double v) { return std::abs(v - value) < 1e-12; }));
    for (double v : values) {
      EXPECT_GE(v, lower);
      EXPECT_LE(v, upper);
    }
    for (const auto& pt : recal.points) EXPECT_EQ(pt.replicate_seeds.size(), 2u);
  }
}

TEST(ValidationStages, DivergingHighStressRunsAreExplained) {
  const CampaignSpec spec = spec_with({"bonds"});
  Measurements m;
  m.direct_shear = {{100, {50, 51}}, {300, {150, 152}}};
  const StagePlan ds = plan_shear_validation(spec, {parameter_set(spec, spec.calibrated), m, std::nullopt});
  const auto a = analyse_shear_validation(
      spec,
      runs_of(
          ds, [](const json&, double s) { return 0.5 * s; }, [](const json&) { return 42.0; }, "300"),
      ds.design.get<ShearValidationDesign>());
  ASSERT_TRUE(a.failed);
  EXPECT_NE(a.message.find("300"), std::string::npos) << a.message;
  EXPECT_NE(a.message.find("shear modulus"), std::string::npos) << a.message;
}

}  // namespace
}  // namespace soilcal::service
