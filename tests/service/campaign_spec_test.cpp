#include <gtest/gtest.h>

#include "../doe/paper_tables.hpp"
#include "core/rigs/presets.hpp"
#include "service/campaign/campaign_spec.hpp"
#include "service/exec/point_job.hpp"
#include "service/pipeline/stages.hpp"
#include "service/pipeline/validation_common.hpp"

namespace soilcal::service {
namespace {
using nlohmann::json;

std::vector<FieldError> errors_of(const json& body) {
  const auto r = parse_campaign_spec(body);
  if (std::holds_alternative<CampaignSpec>(r)) return {};
  return std::get<std::vector<FieldError>>(r);
}

bool has_error(const std::vector<FieldError>& errors, const std::string& field, const std::string& fragment) {
  for (const auto& e : errors)
    if (e.field == field && e.problem.find(fragment) != std::string::npos) return true;
  return false;
}

TEST(CampaignSpec, DefaultsAreThePapersPlanAndTable1) {
  const auto spec = std::get<CampaignSpec>(parse_campaign_spec(json::object()));
  EXPECT_EQ(spec.pb.runs, 12);
  EXPECT_EQ(spec.pb.max_factors, 3);
  EXPECT_EQ(spec.sa.steps, 5);
  EXPECT_EQ(spec.bb.center_points, 5);
  EXPECT_DOUBLE_EQ(spec.target.mean_deg, 44.32);
  EXPECT_DOUBLE_EQ(spec.target.sd_deg, 2.001);
  const auto& levels = test::paper_tables().at("pb_levels");
  ASSERT_EQ(spec.factors.size(), levels.size());
  for (const auto& f : spec.factors) {
    SCOPED_TRACE(f.symbol);
    const auto& l = levels.at(f.symbol);
    EXPECT_EQ(f.parameter, l["name"].get<std::string>());
    EXPECT_DOUBLE_EQ(f.low, l["low"].get<double>());
    EXPECT_DOUBLE_EQ(f.high, l["high"].get<double>());
  }
  // Parameters not varied are Table 6's.
  const json params = parameter_set(spec, {{"soil_soil_static_friction", 0.5}});
  const auto& t6 = test::paper_tables().at("calibrated_table_6");
  EXPECT_DOUBLE_EQ(params["soil_soil_static_friction"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(params["density_kg_m3"].get<double>(), t6["density_kg_m3"].get<double>());
  EXPECT_DOUBLE_EQ(params["bond_critical_normal_stress_Pa"].get<double>(),
                   t6["bond_critical_normal_stress_Pa"].get<double>());
  // The normalised spec parses back to the same thing.
  EXPECT_EQ(to_json(std::get<CampaignSpec>(parse_campaign_spec(to_json(spec)))), to_json(spec));
}

// The default preset calibrates (standard: envelope angle, a pilot of 5); quick is a smoke test
// without a pilot unless asked for; an explicit estimator or pilot wins over the preset's.
TEST(CampaignSpec, ThePresetDecidesTheEstimatorAndThePilotUnlessTheBodyDoes) {
  const auto standard = std::get<CampaignSpec>(parse_campaign_spec(json::object()));
  EXPECT_EQ(standard.preset, "standard");
  EXPECT_EQ(standard.target.aor_estimator, "envelope");
  EXPECT_EQ(standard.pilot.replicates, 5);
  const auto quick = std::get<CampaignSpec>(parse_campaign_spec(json{{"preset", "quick"}}));
  EXPECT_EQ(quick.target.aor_estimator, "sectors");
  EXPECT_EQ(quick.pilot.replicates, 0);
  const auto asked = std::get<CampaignSpec>(parse_campaign_spec(
      json{{"preset", "quick"}, {"target", {{"aor_estimator", "views"}}}, {"plan", {{"pilot", {{"replicates", 3}}}}}}));
  EXPECT_EQ(asked.target.aor_estimator, "views");
  EXPECT_EQ(asked.pilot.replicates, 3);
  EXPECT_EQ(to_json(std::get<CampaignSpec>(parse_campaign_spec(to_json(asked)))), to_json(asked));
  EXPECT_TRUE(
      has_error(errors_of(json{{"target", {{"aor_estimator", "highest"}}}}), "target.aor_estimator", "envelope"));
}

// issue 14, part 4: the spec chooses the rolling model; it is part of every validation test (no
// twins across models) and of the job, and an unknown name is an error result, not a crash
TEST(CampaignSpec, TheRollingModelIsChosenAndCarriedToTheRuns) {
  EXPECT_EQ(std::get<CampaignSpec>(parse_campaign_spec(json::object())).rolling, "epsd");
  const auto a = std::get<CampaignSpec>(parse_campaign_spec(json{{"rolling", "type_a"}}));
  EXPECT_EQ(a.rolling, "type_a");
  EXPECT_EQ(to_json(std::get<CampaignSpec>(parse_campaign_spec(to_json(a)))), to_json(a));
  EXPECT_TRUE(has_error(errors_of(json{{"rolling", "spring"}}), "rolling", "type_a"));
  EXPECT_EQ(validation::aor_test(a)["rolling"], "type_a");
  EXPECT_EQ(validation::shear_test(a, 100.0)["rolling"], "type_a");
  PointJob job;
  job.rolling = "type_a";
  EXPECT_EQ(point_job_from_json(to_json(job)).rolling, "type_a");
  job.rolling = "spring";
  const PointResult r = run_point(job, {}, std::atomic<bool>{false});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("type_a"), std::string::npos) << r.error;
}

// issue 14, part 5: the validation may run on the fine direct shear rig (1.05 mm); the choice is
// part of its tests (a fine run is never the twin of a preset one) and of the job; the default
// keeps the test key it always had, so stored runs stay served by the cache
TEST(CampaignSpec, TheDirectShearRigIsChosenAndCarriedToTheRuns) {
  const auto defaults = std::get<CampaignSpec>(parse_campaign_spec(json::object()));
  EXPECT_EQ(defaults.validate.shear_rig, "preset");
  EXPECT_FALSE(validation::shear_test(defaults, 100.0).contains("shear_rig"));
  const auto fine =
      std::get<CampaignSpec>(parse_campaign_spec(json{{"plan", {{"validate", {{"shear_rig", "fine"}}}}}}));
  EXPECT_EQ(fine.validate.shear_rig, "fine");
  EXPECT_EQ(to_json(std::get<CampaignSpec>(parse_campaign_spec(to_json(fine)))), to_json(fine));
  EXPECT_EQ(validation::shear_test(fine, 100.0)["shear_rig"], "fine");
  EXPECT_NE(validation::shear_test(fine, 100.0), validation::shear_test(defaults, 100.0));
  EXPECT_TRUE(has_error(errors_of(json{{"plan", {{"validate", {{"shear_rig", "coarse"}}}}}}), "plan.validate.shear_rig",
                        "fine"));
  PointJob job;
  job.rig = "shear";
  job.shear_rig = "fine";
  EXPECT_EQ(point_job_from_json(to_json(job)).shear_rig, "fine");
  job.normal_stress_kPa = 100;
  job.shear_rig = "coarse";
  const PointResult r = run_point(job, {}, std::atomic<bool>{false});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("fine"), std::string::npos) << r.error;
}

// issue 14: the campaign's result states the preset's bias against the 1.5 mm particles, and
// says when the campaign's rolling model or estimator is not the one measured
TEST(CampaignResult, StatesThePresetsBiasAgainstTheFinestResolution) {
  const auto spec = std::get<CampaignSpec>(parse_campaign_spec(json::object()));
  const json r = campaign_result(store::CampaignRecord{}, spec, CampaignHistory({}));
  const json& b = r.at("preset_bias");
  const core::ResolutionBias expected = core::aor_resolution_bias(core::Preset::standard);
  EXPECT_EQ(b.at("estimator"), "envelope");
  ASSERT_TRUE(expected.table6_deg);
  EXPECT_EQ(b.at("table6_deg"), *expected.table6_deg);
  EXPECT_EQ(b.at("gamma_high_deg").is_null(), !expected.gamma_high_deg);
  ASSERT_TRUE(expected.pb_design);  // the bias over the screening's points, not only three
  EXPECT_EQ(b.at("over_pb_design").at("points"), expected.pb_design->points);
  EXPECT_EQ(b.at("over_pb_design").at("rms_deg"), expected.pb_design->rms_deg);
  EXPECT_EQ(b.at("over_pb_design").at("columns_standing"), expected.pb_design->columns);
  EXPECT_FALSE(b.contains("note"));
  const auto type_a = std::get<CampaignSpec>(parse_campaign_spec(json{{"rolling", "type_a"}}));
  EXPECT_NE(preset_bias(type_a).at("note").get<std::string>().find("type_a"), std::string::npos);
}

TEST(CampaignSpec, EveryProblemIsReportedWithItsFieldAndRange) {
  const auto e = errors_of(json::parse(R"({
    "preset": "fast", "seed": -3, "colour": "red",
    "factors": [{"parameter": "soil_soil_static_friction", "low": 0.9, "high": 0.3},
                {"parameter": "soil_soil_restitution", "low": 0.0, "high": 0.5},
                {"parameter": "warp_drive", "low": 0, "high": 1}],
    "target": {"aor_mean_deg": 120},
    "plan": {"pb": {"runs": 10, "alpha": 2}, "sa": {"rule": "zigzag"}, "verify": {"replicates": 1}}
  })"));
  EXPECT_TRUE(has_error(e, "preset", "quick")) << e.size();
  EXPECT_TRUE(has_error(e, "seed", "non-negative"));
  EXPECT_TRUE(has_error(e, "colour", "unknown field"));
  EXPECT_TRUE(has_error(e, "factors[0].high", "greater than low"));
  EXPECT_TRUE(has_error(e, "factors[1].low", "(0, 1]"));  // restitution must be > 0
  EXPECT_TRUE(has_error(e, "factors[2].parameter", "known parameter"));
  EXPECT_TRUE(has_error(e, "target.aor_mean_deg", "[5, 85]"));
  EXPECT_TRUE(has_error(e, "plan.pb.runs", "8, 12, 16, 20, 24"));
  EXPECT_TRUE(has_error(e, "plan.pb.alpha", "[0.0001, 0.5]"));
  EXPECT_TRUE(has_error(e, "plan.sa.rule", "sign"));
  EXPECT_TRUE(has_error(e, "plan.verify.replicates", "[2, 50]"));
  EXPECT_TRUE(has_error(errors_of(json::array()), "", "object"));
  EXPECT_TRUE(has_error(errors_of({{"fixed", {{"soil_soil_static_friction", 0.5}}}}), "fixed.soil_soil_static_friction",
                        "also a factor"));
}

TEST(CampaignSpec, ValidationFieldsAreCheckedAndNamed) {
  const auto e = errors_of(json::parse(R"({
    "calibrated_parameters": {"soil_soil_static_friction": -1.0, "warp": 1},
    "measurements": {"direct_shear": [{"normal_stress_kPa": -5, "shear_strength_kPa": [10]}]},
    "plan": {"validate": {"candidates": ["bonds", "magic"], "replicates": 0, "alpha": 0.9, "colour": 1}}
  })"));
  EXPECT_TRUE(has_error(e, "calibrated_parameters.soil_soil_static_friction", "[0, ")) << e.size();
  EXPECT_TRUE(has_error(e, "calibrated_parameters.warp", "unknown parameter"));
  EXPECT_TRUE(has_error(e, "measurements.direct_shear[0].normal_stress_kPa", ""));
  EXPECT_TRUE(has_error(e, "plan.validate.candidates", "bonds, surface_energy, sliding_friction"));
  EXPECT_TRUE(has_error(e, "plan.validate.replicates", "[1, 10]"));
  EXPECT_TRUE(has_error(e, "plan.validate.alpha", "[0.0001, 0.5]"));
  EXPECT_TRUE(has_error(e, "plan.validate.colour", "unknown field"));

  const auto ok = parse_campaign_spec(json::parse(R"({
    "calibrated_parameters": {"soil_soil_static_friction": 0.6},
    "measurements": {"direct_shear": [{"normal_stress_kPa": 50, "shear_strength_kPa": [30, 32]},
                                      {"normal_stress_kPa": 100, "shear_strength_kPa": [55, 57]}]},
    "plan": {"validate": {"candidates": ["sliding_friction", "bonds"]}}})"));
  ASSERT_TRUE(std::holds_alternative<CampaignSpec>(ok));
  const CampaignSpec& spec = std::get<CampaignSpec>(ok);
  EXPECT_EQ(spec.calibrated.at("soil_soil_static_friction"), 0.6);
  EXPECT_EQ(spec.validate.candidates, (std::vector<std::string>{"sliding_friction", "bonds"}));
  EXPECT_EQ(to_json(std::get<CampaignSpec>(parse_campaign_spec(to_json(spec)))), to_json(spec));
}

// The surface's wanted prediction SE: 1 deg by default, 0 turns the sizing off, a bad value is named.
TEST(CampaignSpec, SurfacePredictionSeHasADefaultRoundTripsAndABadValueIsNamed) {
  const auto defaults = std::get<CampaignSpec>(parse_campaign_spec(json::object()));
  EXPECT_EQ(defaults.bb.prediction_se_deg, 1.0);
  EXPECT_EQ(to_json(defaults)["plan"]["bb"]["prediction_se_deg"], 1.0);
  const auto off =
      std::get<CampaignSpec>(parse_campaign_spec(json::parse(R"({"plan": {"bb": {"prediction_se_deg": 0}}})")));
  EXPECT_EQ(off.bb.prediction_se_deg, 0.0);
  EXPECT_EQ(to_json(std::get<CampaignSpec>(parse_campaign_spec(to_json(off)))), to_json(off));
  for (const json& bad : {json(-0.5), json(46), json("1"), json(nullptr)}) {
    SCOPED_TRACE(bad.dump());
    const auto e = errors_of({{"plan", {{"bb", {{"prediction_se_deg", bad}}}}}});
    ASSERT_EQ(e.size(), 1u);
    EXPECT_TRUE(has_error(e, "plan.bb.prediction_se_deg", "[0, 45]")) << e[0].field << ": " << e[0].problem;
  }
}

// The cap of a follow-up effects stage's seeds (effects_2): on by default at 2, the seed that pairs.
TEST(CampaignSpec, MaxEffectSeedsHasADefaultRoundTripsAndABadValueIsNamed) {
  const auto defaults = std::get<CampaignSpec>(parse_campaign_spec(json::object()));
  EXPECT_EQ(defaults.validate.effect_seeds, 1);
  EXPECT_EQ(defaults.validate.max_effect_seeds, 2);
  EXPECT_EQ(to_json(defaults)["plan"]["validate"]["max_effect_seeds"], 2);
  const auto given = std::get<CampaignSpec>(
      parse_campaign_spec(json::parse(R"({"plan": {"validate": {"effect_seeds": 2, "max_effect_seeds": 5}}})")));
  EXPECT_EQ(given.validate.max_effect_seeds, 5);
  EXPECT_EQ(to_json(given)["plan"]["validate"]["max_effect_seeds"], 5);
  EXPECT_EQ(to_json(std::get<CampaignSpec>(parse_campaign_spec(to_json(given)))), to_json(given));
  for (const json& bad : {json(0), json(11), json(2.5), json("3"), json(nullptr)}) {
    SCOPED_TRACE(bad.dump());
    const auto e = errors_of({{"plan", {{"validate", {{"max_effect_seeds", bad}}}}}});
    ASSERT_EQ(e.size(), 1u);
    EXPECT_TRUE(has_error(e, "plan.validate.max_effect_seeds", "[1, 10]")) << e[0].field << ": " << e[0].problem;
  }
}

TEST(CampaignSpec, AgreementTolerancesHaveDefaultsRoundTripAndABadValueIsNamed) {
  const auto defaults = std::get<CampaignSpec>(parse_campaign_spec(json::object()));
  EXPECT_EQ(to_json(defaults)["plan"]["validate"]["aor_tolerance_deg"], 3.0);
  EXPECT_EQ(to_json(defaults)["plan"]["validate"]["shear_tolerance"], 0.15);
  const auto given = std::get<CampaignSpec>(parse_campaign_spec(
      json::parse(R"({"plan": {"validate": {"aor_tolerance_deg": 1.5, "shear_tolerance": 0.1}}})")));
  EXPECT_EQ(given.validate.aor_tolerance_deg, 1.5);
  EXPECT_EQ(given.validate.shear_tolerance, 0.1);
  EXPECT_EQ(to_json(std::get<CampaignSpec>(parse_campaign_spec(to_json(given)))), to_json(given));
  for (const auto& [field, bad] : std::vector<std::pair<std::string, json>>{{"aor_tolerance_deg", 0.0},
                                                                            {"aor_tolerance_deg", 90},
                                                                            {"aor_tolerance_deg", "3"},
                                                                            {"shear_tolerance", -0.1},
                                                                            {"shear_tolerance", 2.0},
                                                                            {"shear_tolerance", nullptr}}) {
    SCOPED_TRACE(field + " " + bad.dump());
    const auto e = errors_of({{"plan", {{"validate", {{field, bad}}}}}});
    ASSERT_EQ(e.size(), 1u);
    EXPECT_TRUE(has_error(e, "plan.validate." + field, "[")) << e[0].field << ": " << e[0].problem;
  }
}

}  // namespace
}  // namespace soilcal::service
