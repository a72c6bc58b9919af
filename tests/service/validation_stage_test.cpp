// The validation stages as pure functions of the spec and stored runs (no simulation): what
// they plan, and what they conclude from given responses.
#include <gtest/gtest.h>

#include <cmath>

#include "service/pipeline/effect_catalogue.hpp"
#include "service/pipeline/stages.hpp"

namespace soilcal::service {
namespace {
using nlohmann::json;

CampaignSpec spec_with(std::vector<std::string> candidates) {
  CampaignSpec s;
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
            (json{{"rig", "shear"}, {"preset", "quick"}, {"normal_stress_kPa", 50.0}}));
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

  const StagePlan effects = plan_effects(spec, *a.analysis);
  const auto e = analyse_effects(spec, runs_of(effects, tau, aor), *a.analysis);
  ASSERT_FALSE(e.failed) << e.message;
  EXPECT_EQ(e.analysis->chosen.value_or(""), "bonds") << json(*e.analysis).dump(2);
  // truth: 30 s / (s + 1e5) = 20 at s = 2e5; the signature is piecewise linear between probes
  EXPECT_NEAR(e.analysis->chosen_value.value(), 2e5, 0.35 * 2e5);

  const StagePlan recal = plan_recalibration(spec, *a.analysis, *e.analysis);
  const auto rc = analyse_recalibration(spec, runs_of(recal, tau, aor), recal.design.get<RecalibrationDesign>(),
                                        *a.analysis, *e.analysis);
  ASSERT_FALSE(rc.failed) << rc.message;
  EXPECT_NEAR(rc.analysis->value, 2e5, 0.1 * 2e5);  // the quadratic refines it
  EXPECT_EQ(rc.analysis->parameters["bonds_enabled"].get<double>(), 1.0);

  const StagePlan confirm = plan_confirmation(spec, *a.analysis, *rc.analysis);
  const auto cf =
      analyse_confirmation(spec, runs_of(confirm, tau, aor), confirm.design.get<ConfirmationDesign>(), *a.analysis);
  ASSERT_FALSE(cf.failed) << cf.message;
  const json report = validation_report(a.analysis, e.analysis, rc.analysis, cf.analysis);
  EXPECT_GT(report["direct_shear_rmse_ratio"].get<double>(), 3.0);
  EXPECT_EQ(report["added_effect"]["name"], "bonds");
  EXPECT_TRUE(report["after"]["angle_of_repose"]["within_measured_sd"].get<bool>());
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
