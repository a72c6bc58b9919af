// The pilot (issue 14): the centre point's seed sd sizes the screening's replicates by power.
#include <gtest/gtest.h>

#include "doe/power.hpp"
#include "service/json/analysis_json.hpp"
#include "service/pipeline/stage_registry.hpp"

namespace soilcal::service {
namespace {
using nlohmann::json;

CampaignSpec defaults(json plan = json::object()) {
  const auto parsed = parse_campaign_spec(json{{"plan", plan}});
  EXPECT_TRUE(std::holds_alternative<CampaignSpec>(parsed));
  return std::get<CampaignSpec>(parsed);
}

TEST(Pilot, IsOnByDefaultOffOnQuickAndRunsTheCentreWithItsOwnSeeds) {
  EXPECT_EQ(defaults().pilot.replicates, 5);
  EXPECT_EQ(std::get<StagePlan>(first_stage(defaults(), {})).id.kind, StageKind::pilot);
  const CampaignSpec quick = std::get<CampaignSpec>(parse_campaign_spec(json{{"preset", "quick"}}));
  EXPECT_EQ(std::get<StagePlan>(first_stage(quick, {})).id.kind, StageKind::screening);
  const CampaignSpec spec = defaults({{"pilot", {{"replicates", 5}}}});
  const auto first = std::get<StagePlan>(first_stage(spec, {}));
  ASSERT_EQ(first.id.kind, StageKind::pilot);
  ASSERT_EQ(first.points.size(), 1u);
  EXPECT_EQ(first.points[0].replicate_seeds.size(), 5u);
  const json coded = json::parse(first.points[0].coded_json);
  for (const auto& [symbol, c] : coded.items()) EXPECT_EQ(c.get<double>(), 0.0) << symbol;
  const json params = json::parse(first.points[0].params_json);
  for (const auto& f : spec.factors)  // the middle of each screening range
    EXPECT_GT(params.at(f.parameter).get<double>(), std::min(f.low, f.high)) << f.parameter;
  EXPECT_EQ(stage_definition(StageKind::pilot).planned_runs(spec), 5);
}

TEST(Pilot, RefusesOneReplicateNamingTheField) {
  const auto parsed = parse_campaign_spec(json{{"plan", {{"pilot", {{"replicates", 1}}}}}});
  ASSERT_TRUE(std::holds_alternative<std::vector<FieldError>>(parsed));
  EXPECT_EQ(std::get<std::vector<FieldError>>(parsed).front().field, "plan.pilot.replicates");
}

TEST(Pilot, SizesTheScreeningForTheWantedEffect) {
  const CampaignSpec spec = defaults({{"pilot", {{"replicates", 5}}}});
  // sigma 1 deg: a 12-run PB of 9 factors leaves 2 residual df, so 2 replicates detect 2 deg.
  const ScreeningSizing quiet = size_screening(spec, 1.0);
  EXPECT_EQ(quiet.replicates, doe::replicates_for_effect(1.0, 12, 10, 2.0, 0.05, 0.8));
  EXPECT_EQ(quiet.replicates, 2);
  EXPECT_EQ(quiet.runs, 2 * 13);
  EXPECT_FALSE(quiet.capped);
  EXPECT_LE(quiet.detectable_deg, 2.0);
  EXPECT_FALSE(quiet.warning);
  // sigma 7 deg (the quick preset): ~ (5.6 x 7 / 2)^2 = 384 factorial runs; plan.max_runs 400
  // allows 30 replicates of 13 runs, short of the power: capped, and the page is warned.
  const ScreeningSizing noisy = size_screening(spec, 7.0);
  EXPECT_TRUE(noisy.capped);
  EXPECT_EQ(noisy.replicates, 400 / 13);
  EXPECT_GT(noisy.detectable_deg, 2.0);
  EXPECT_GT(noisy.detectable_deg, spec.target.sd_deg);
  ASSERT_TRUE(noisy.warning);
  EXPECT_NE(noisy.warning->find("plan.max_runs"), std::string::npos) << *noisy.warning;
}

TEST(Pilot, ItsAnalysisPlansTheSizedScreening) {
  const CampaignSpec spec = defaults({{"pilot", {{"replicates", 4}}}});
  const StagePlan pilot = plan_pilot(spec);
  std::vector<store::RunRecord> runs;
  const std::vector<double> angles{40.0, 41.0, 39.5, 40.5};  // sd 0.65 deg
  for (std::size_t r = 0; r < angles.size(); ++r) {
    store::RunRecord run;
    run.id = static_cast<std::int64_t>(r + 1);
    run.replicate = static_cast<int>(r);
    run.status = store::to_string(store::RunState::done);
    run.response = angles[r];
    run.coded_json = pilot.points[0].coded_json;
    run.params_json = pilot.points[0].params_json;
    runs.push_back(run);
  }
  const auto a = analyse_pilot(spec, runs);
  ASSERT_TRUE(a.analysis) << a.message;
  EXPECT_NEAR(a.analysis->response.sd, 0.6455, 1e-4);
  EXPECT_EQ(a.analysis->sizing.replicates, size_screening(spec, a.analysis->response.sd).replicates);

  store::StageRecord stage;
  stage.name = stage_name(StageKind::pilot);
  stage.state = store::to_string(store::StageState::done);
  stage.design_json = pilot.design.dump();
  stage.analysis_json = json(*a.analysis).dump();
  const CampaignHistory history({stage});
  const StageContext context{spec, history, stage, runs, [] { return Measurements{}; }};
  const NextStage next = stage_definition(stage).next(context);
  ASSERT_TRUE(next.plan);
  EXPECT_EQ(next.plan->id.kind, StageKind::screening);
  EXPECT_EQ(next.plan->points.front().replicate_seeds.size(), static_cast<std::size_t>(a.analysis->sizing.replicates));

  runs.resize(1);  // one run gives no sd
  EXPECT_TRUE(analyse_pilot(spec, runs).failed);
}

// The path check (issue 14): the best step and its neighbours on fresh seeds; the fresh runs
// choose the Box-Behnken centre, and a margin under 2 SE is reported as undetermined.
std::vector<store::RunRecord> check_runs(const StagePlan& plan, const std::vector<std::vector<double>>& angles) {
  std::vector<store::RunRecord> runs;
  for (std::size_t p = 0; p < angles.size(); ++p)
    for (std::size_t r = 0; r < angles[p].size(); ++r) {
      store::RunRecord run;
      run.id = static_cast<std::int64_t>(runs.size() + 1);
      run.point_index = static_cast<int>(p);
      run.replicate = static_cast<int>(r);
      run.status = store::to_string(store::RunState::done);
      run.response = angles[p][r];
      run.coded_json = plan.points[p].coded_json;
      run.params_json = plan.points[p].params_json;
      runs.push_back(run);
    }
  return runs;
}

TEST(PathCheck, FreshSeedsChooseTheCentreAndSayWhenTheyCannot) {
  const CampaignSpec spec = defaults();
  EXPECT_EQ(spec.sa.check_replicates, 3);
  PathDesign path;
  for (int i = 0; i < 5; ++i) {
    PathPoint p;
    p.step = i;
    for (const auto& f : spec.factors) {
      p.coded[f.symbol] = 0.1 * i;
      p.natural[f.symbol] = f.low + 0.1 * i * (f.high - f.low);
    }
    path.points.push_back(p);
  }
  PathAnalysis walked;
  walked.best_step = 4;  // the last step: only one neighbour
  const StagePlan plan = plan_path_check(spec, path, walked);
  ASSERT_EQ(plan.id.kind, StageKind::path_check);
  ASSERT_EQ(plan.points.size(), 2u);
  EXPECT_EQ(plan.points[0].replicate_seeds.size(), 3u);
  EXPECT_NE(plan.points[0].replicate_seeds, plan.points[1].replicate_seeds);
  const auto design = json::parse(plan.design.dump()).get<PathCheckDesign>();
  EXPECT_EQ(design.steps, (std::vector<int>{3, 4}));

  // step 3 is clearly closer to 44.32 on the fresh seeds than the path's best run, step 4
  const auto clear = analyse_path_check(spec, check_runs(plan, {{44.0, 44.5, 44.2}, {47.0, 47.4, 46.8}}), design);
  ASSERT_TRUE(clear.analysis) << clear.message;
  EXPECT_EQ(clear.analysis->chosen_step, 3);
  EXPECT_EQ(clear.analysis->runner_up, 4);
  EXPECT_TRUE(clear.analysis->determined);
  EXPECT_NE(clear.message.find("path's best run was step 4"), std::string::npos) << clear.message;
  // within their noise: the closer is taken and the choice is reported as undetermined
  const auto noisy = analyse_path_check(spec, check_runs(plan, {{41.0, 47.0, 44.0}, {43.0, 47.5, 45.5}}), design);
  ASSERT_TRUE(noisy.analysis);
  EXPECT_FALSE(noisy.analysis->determined);
  EXPECT_GT(noisy.analysis->margin_se_deg, 0.0);
  EXPECT_NE(noisy.message.find("undetermined"), std::string::npos) << noisy.message;
  // its row centres the surface on the chosen step
  EXPECT_EQ(stage_definition(StageKind::path_check).planned_runs(spec), 9);
  EXPECT_FALSE(stage_definition(StageKind::path_check)
                   .expected(std::get<CampaignSpec>(parse_campaign_spec(json{{"preset", "quick"}}))));
}

}  // namespace
}  // namespace soilcal::service
