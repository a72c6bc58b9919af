// The validation stages as pure functions of the spec and stored runs (no simulation): what
// they plan, and what they conclude from given responses.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "service/pipeline/effect_catalogue.hpp"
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
  m.aor_deg = {40, 42, 44};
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
  EXPECT_EQ(json::parse(plan.points[0].test_json),
            (json{{"rig", "shear"}, {"preset", "quick"}, {"rolling", "epsd"}, {"normal_stress_kPa", 50.0}}));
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
  const auto e = analyse_effects(spec, runs_of(effects, tau, aor), *a.analysis);
  ASSERT_FALSE(e.failed) << e.message;
  EXPECT_EQ(e.analysis->outcome, doe::EvidenceOutcome::identified) << e.message;
  EXPECT_EQ(e.analysis->chosen.value_or(""), "bonds") << json(*e.analysis).dump(2);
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
  const auto rc = analyse_recalibration(spec, runs_of(recal, tau, aor), recal.design.get<RecalibrationDesign>(),
                                        *a.analysis, *e.analysis);
  ASSERT_FALSE(rc.failed) << rc.message;
  EXPECT_NEAR(rc.analysis->value, 2e5, 0.1 * 2e5);  // the quadratic refines it
  EXPECT_EQ(rc.analysis->parameters["bonds_enabled"].get<double>(), 1.0);

  const StagePlan confirm = plan_confirmation(spec, *a.analysis, *rc.analysis);
  // Confirmed on seeds neither the ds stage nor the recalibration ran.
  std::set<std::int64_t> used;
  for (const StagePlan* p : {&ds, &effects, &recal})
    for (const auto& pt : p->points) used.insert(pt.replicate_seeds.begin(), pt.replicate_seeds.end());
  for (const auto& pt : confirm.points)
    for (auto seed : pt.replicate_seeds) EXPECT_FALSE(used.count(seed)) << "confirmation reuses seed " << seed;
  const auto cf =
      analyse_confirmation(spec, runs_of(confirm, tau, aor), confirm.design.get<ConfirmationDesign>(), *a.analysis);
  ASSERT_FALSE(cf.failed) << cf.message;
  const json report = validation_report(a.analysis, e.analysis, rc.analysis, cf.analysis);
  EXPECT_GT(report["direct_shear_rmse_ratio"].get<double>(), 3.0);
  EXPECT_EQ(report["added_effect"]["name"], "bonds");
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
  const auto e = analyse_effects(spec, runs_of(effects, tau, aor), *a.analysis);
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

TEST(ValidationStages, NoResidualAddsNothing) {
  const CampaignSpec spec = spec_with({"bonds"});
  const json base = parameter_set(spec, spec.calibrated);
  const StagePlan ds = plan_shear_validation(spec, {base, offset_measurements(0.0), std::nullopt});
  const auto a =
      analyse_shear_validation(spec,
                               runs_of(
                                   ds, [](const json&, double s) { return 0.5 * s; }, [](const json&) { return 42.0; }),
                               ds.design.get<ShearValidationDesign>());
  ASSERT_FALSE(a.failed);
  EXPECT_FALSE(a.analysis->significant);
  const json report = validation_report(a.analysis, std::nullopt, std::nullopt, std::nullopt);
  EXPECT_TRUE(report["added_effect"].is_null());
  EXPECT_EQ(report["outcome"], "nothing_to_add");
  EXPECT_TRUE(report["validated"].get<bool>());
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
