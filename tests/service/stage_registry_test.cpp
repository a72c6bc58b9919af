// The stage table and the typed stage documents (issue 12): every kind has a row and a name that
// parses back; every design and analysis survives its JSON round trip.
#include <gtest/gtest.h>

#include "service/json/analysis_json.hpp"
#include "service/pipeline/stage_registry.hpp"

namespace soilcal::service {
namespace {
using nlohmann::json;

TEST(StageRegistry, EveryKindHasOneRowAndANameThatParsesBack) {
  std::set<StageKind> kinds;
  for (const auto& row : stage_table()) {
    EXPECT_TRUE(kinds.insert(row.kind).second) << stage_name(row.kind) << " has two rows";
    const auto parsed = parse_stage_name(stage_name(row.kind));
    ASSERT_TRUE(parsed);
    EXPECT_EQ(parsed->kind, row.kind);
    EXPECT_EQ(&stage_definition(row.kind), &row);
  }
  EXPECT_EQ(kinds.size(), 11u);
  EXPECT_EQ(stage_name(StageId{StageKind::verification, 3}), "verify_3");
  EXPECT_EQ(parse_stage_name("verify_3"), (StageId{StageKind::verification, 3}));
  EXPECT_EQ(stage_name(StageId{StageKind::tillage, 2}), "tillage_2");
  EXPECT_EQ(parse_stage_name("tillage_12"), (StageId{StageKind::tillage, 12}));
  EXPECT_EQ(stage_name(StageId{StageKind::effects, 2}), "effects_2");  // more seeds (plan.validate.max_effect_seeds)
  EXPECT_EQ(parse_stage_name("effects_2"), (StageId{StageKind::effects, 2}));
  EXPECT_EQ(stage_name(StageId{StageKind::screening, 2}), "pb_2");  // more replicates (plan.pb.detectable_deg)
  EXPECT_EQ(parse_stage_name("pb_2"), (StageId{StageKind::screening, 2}));
  EXPECT_EQ(seed_key(StageId{StageKind::screening, 2}), seed_key(StageId{StageKind::screening}));
  EXPECT_EQ(stage_name(StageId{StageKind::shear_validation, 2}), "ds_2");  // a residual re-checked on more seeds
  EXPECT_EQ(parse_stage_name("ds_2"), (StageId{StageKind::shear_validation, 2}));
  EXPECT_EQ(stage_name(StageId{StageKind::surface, 2}), "bb_2");  // more replicates (plan.bb.prediction_se_deg)
  EXPECT_EQ(seed_key(StageId{StageKind::surface, 2}), seed_key(StageId{StageKind::surface}));
  EXPECT_EQ(stage_name(StageId{StageKind::path, 2}),
            "sa");  // only pb, bb, verify, ds, effects and tillage are numbered
  for (const char* bad : {"", "verify_", "verify_1", "verify_0", "verify_02", "verify_x", "PB", "pb ", "verify_2a",
                          "pb_1", "bb_1", "sa_2", "tillage_1", "tillage_", "ds_1", "effects_1", "recal_2"})
    EXPECT_FALSE(parse_stage_name(bad)) << bad;
}

TEST(StageRegistry, TheCalibrationChainIsExpectedAndTheValidationOnlyWithMeasurements) {
  CampaignSpec spec;
  std::vector<std::string> expected;
  for (const auto& row : stage_table())
    if (row.expected(spec)) expected.push_back(stage_name(row.kind));
  EXPECT_EQ(expected, (std::vector<std::string>{"pilot", "pb", "sa", "sa_check", "bb", "verify"}));
  CampaignSpec quick = spec;  // a smoke test: no pilot, no path check
  quick.pilot.replicates = quick.sa.check_replicates = 0;
  expected.clear();
  for (const auto& row : stage_table())
    if (row.expected(quick)) expected.push_back(stage_name(row.kind));
  EXPECT_EQ(expected, (std::vector<std::string>{"pb", "sa", "bb", "verify"}));
  spec.measurements = {{"direct_shear", json::array({json::object(), json::object(), json::object()})}};
  EXPECT_TRUE(stage_definition(StageKind::shear_validation).expected(spec));
  EXPECT_EQ(stage_definition(StageKind::shear_validation).planned_runs(spec), 3 * spec.validate.replicates);
  EXPECT_FALSE(stage_definition(StageKind::effects).expected(spec));
}

TEST(StageRegistry, AGivenSetWithoutShearMeasurementsCannotStart) {
  CampaignSpec spec;
  spec.calibrated = {{"soil_soil_static_friction", 0.5}};
  const auto first = first_stage(spec, Measurements{});
  ASSERT_TRUE(std::holds_alternative<std::string>(first));
  EXPECT_NE(std::get<std::string>(first).find("direct shear"), std::string::npos);
  // the defaults on quick (no pilot): the paper's 9 factors
  const auto parsed = parse_campaign_spec(json{{"preset", "quick"}});
  ASSERT_TRUE(std::holds_alternative<CampaignSpec>(parsed));
  const auto screening = first_stage(std::get<CampaignSpec>(parsed), Measurements{});
  ASSERT_TRUE(std::holds_alternative<StagePlan>(screening));
  EXPECT_EQ(std::get<StagePlan>(screening).id.kind, StageKind::screening);
  EXPECT_EQ(std::get<StagePlan>(screening).points.size(), 13u);  // 12 runs + 1 centre point
}

template <class T>
void expect_round_trip(const T& value) {
  const json once = value;
  const json twice = once.get<T>();
  EXPECT_EQ(once, twice) << once.dump(1);
}

TEST(StageDocuments, SurviveTheirJsonRoundTrip) {
  ScreeningAnalysis s;
  s.regression = {{"std_dev", 1.5}, {"runs", 12}, {"r2", 0.9}};
  s.residual_sd = 1.5;
  s.runs = 12;
  s.effects = {{"A", "poisson_ratio", 2.0, 3.0, 0.01, true}, {"B", "x", 0.1, 0.2, std::nullopt, false}};
  s.selected = {"A", "B"};
  s.significant_count = 1;
  s.note = "few";
  s.curvature = Curvature{1, 2, -1};
  expect_round_trip(s);
  const auto back = json(s).get<ScreeningAnalysis>();
  EXPECT_EQ(back.residual_sd, 1.5);
  EXPECT_FALSE(back.effects[1].p);

  PathDesign p{"ascent", {{"A", 1}}, 3, {{0, {{"A", -1}}, {{"A", 0.2}}, 40, false}}, {"A"}, 44.32};
  expect_round_trip(p);
  expect_round_trip(PathAnalysis{{{0, {40, 1, 3, {}}, 9.7, 41, {{"A", 0.2}}}}, 0, 9.7, 44.32});

  TargetSolution sol{{{"A", 0.1}}, {{"poisson_ratio", 0.3}}, 44.3, 43, 45.6, 0.1, 0.8, {{"poisson_ratio", 0.3}}};
  expect_round_trip(
      SurfaceDesign{{{"kind", "box_behnken"}}, {{"A", 0.2, 0.4}}, {{"A", "poisson_ratio"}}, {{"x", 1}}, 2, 1, {}});
  const SurfaceSizing sized{{1.3, 24, {"pilot", "sa"}}, 1.0, 0.75, 2, false, 0.80};
  expect_round_trip(
      SurfaceDesign{{{"kind", "box_behnken"}}, {{"A", 0.2, 0.4}}, {{"A", "poisson_ratio"}}, {{"x", 1}}, 2, 2, sized});
  // a design and a solution stored before the surface was sized read back with one replicate
  json unsized = json(SurfaceDesign{{{"kind", "box_behnken"}}, {{"A", 0.2, 0.4}}, {}, {}, 2, 1, {}});
  unsized.erase("replicates");
  unsized.erase("sizing");
  EXPECT_EQ(unsized.get<SurfaceDesign>().replicates, 1);
  EXPECT_FALSE(unsized.get<SurfaceDesign>().sizing);
  json old_solution = json(sol);
  old_solution.erase("prediction_se_deg");
  EXPECT_FALSE(old_solution.get<TargetSolution>().prediction_se_deg);
  expect_round_trip(SurfaceAnalysis{{{"r2", 0.95}}, 0.95, true, {40, 50}, {sol}, {{{{"A", 0.1}}, 44.0, 5}}, {}});
  expect_round_trip(SurfaceAnalysis{{{"r2", 0.95}}, 0.95, true, {40, 50}, {sol}, {}, SeedNoise{2.4, 60, {"bb"}}});
  // an analysis stored before the surface kept its runs reads back with none
  json old = json(SurfaceAnalysis{{{"r2", 0.95}}, 0.95, true, {40, 50}, {sol}, {}, {}});
  old.erase("observations");
  EXPECT_TRUE(old.get<SurfaceAnalysis>().observations.empty());
  expect_round_trip(VerificationDesign{2, sol});
  expect_round_trip(
      VerificationAnalysis{{44, 1, 5, {43, 44, 45, 44, 44}}, 44.32, 2, -0.7, true, -0.3, 4.2, 0.77, true});

  doe::EnvelopeComparison cmp;
  cmp.levels.push_back({100, 60, 2, 3, 50, 1, 2, 10, 2.2, -0.16, 0.01, true});
  cmp.measured.n = 6;
  ShearValidationDesign d{{{"x", 1}},        {100, 200},   {{100, 60}, {200, 110}},
                          {44.32, 2, 3, {}}, std::nullopt, std::nullopt};
  expect_round_trip(d);
  doe::ResidualCheck check;
  check.observables.push_back({"aor", 0, 8.5, 1.2, 7.1, 2.0, 0.02, 5.4, true});
  check.tests.push_back({"aor", 1, 5.4, 0.02, true});
  check.failed_tests = {"aor"};
  check.significant = true;
  ShearValidationDesign rechecking = d;
  rechecking.recheck = ResidualRecheck{{"aor"}, 0.8, check};
  expect_round_trip(rechecking);
  doe::AgreementCheck agreement = doe::check_agreement(check, {3.0});
  EXPECT_EQ(agreement.verdict, doe::Agreement::fails);
  ShearValidation v{
      d, cmp, {{100, 50}}, true, check, agreement, {"direct_shear at 50 kPa: fewer than 2 specimens measured"}};
  v.design.aor_base = SampleStats{44, 1, 3, {43, 44, 45}};
  expect_round_trip(v);

  EffectsAnalysis e;
  e.outcome = doe::EvidenceOutcome::identified;
  e.evidence = {{"outcome", "identified"}, {"candidates", {{{"name", "bonds"}, {"explained_fraction", 0.9}}}}};
  e.signatures.emplace("bonds",
                       doe::EffectSignature{"bonds", "p", false, {0, 1e5}, 0, {{50, 100}, {60, 110}}, {44, 44}});
  e.reason = "bonds explain 90 %";
  e.chosen = "bonds";
  e.chosen_value = 2e5;
  e.seeds = {2, "2 seeds per value"};
  e.too_noisy = {{"surface_energy", 12}};
  expect_round_trip(e);
  EXPECT_EQ(json(e).get<EffectsAnalysis>().signatures.at("bonds").name, "bonds");
  EXPECT_EQ(json(e).get<EffectsAnalysis>().too_noisy.at("surface_energy"), 12);
  expect_round_trip(EffectsDesign{{"bonds"}, {{"bonds", {0, 1e5}}}, {2, "2 seeds per value"}});
  // stored before effects_2 existed: no seeds, one seed as then
  json old_design = EffectsDesign{{"bonds"}, {{"bonds", {0, 1e5}}}, {3, "x"}};
  old_design.erase("seeds");
  EXPECT_EQ(old_design.get<EffectsDesign>().seeds.seeds, 1);
  expect_round_trip(RecalibrationDesign{"bonds", "p", {1, 2, 3}});
  expect_round_trip(Recalibration{"bonds",
                                  "p",
                                  2,
                                  {1.5, 3, 0.95, true, false, 1.2},
                                  {1, 2},
                                  44,
                                  0.1,
                                  2,
                                  0.95,
                                  true,
                                  false,
                                  {1, 2, 3},
                                  {44, 44, 44},
                                  {{1, 2}, {1, 2}, {1, 2}},
                                  {{4, 3}, {9, 3}},
                                  {0.25, 6},
                                  {{"p", 2}}});
  expect_round_trip(ConfirmationDesign{{{"p", 2}}});
  expect_round_trip(Confirmation{cmp, {{100, 59}}, {44, 1, 2, {43, 45}}, {{"p", 2}}, true, check, agreement});
  // stored before agreement existed: a passing residual reads back undetermined, never agreement
  json old_ds = v;
  old_ds.erase("agreement");
  EXPECT_EQ(old_ds.get<ShearValidation>().agreement.verdict, doe::Agreement::fails);
  old_ds["residual"]["significant"] = false;
  EXPECT_EQ(old_ds.get<ShearValidation>().agreement.verdict, doe::Agreement::undetermined);
}

TEST(StageDocuments, AMissingFieldIsNamed) {
  json j = VerificationAnalysis{};
  j.erase("passed");
  try {
    (void)j.get<VerificationAnalysis>();
    FAIL() << "read an analysis without 'passed'";
  } catch (const json::exception& e) {
    EXPECT_NE(std::string(e.what()).find("passed"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace soilcal::service
