// The Box-Behnken surface's replicates sized by the seed noise seen before it (SurfaceSizing,
// pooled_seed_noise): what a campaign with a pilot runs, and what one without keeps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "service/pipeline/stage_registry.hpp"
#include "service/pipeline/stages.hpp"

namespace soilcal::service {
namespace {

using nlohmann::json;

CampaignSpec default_spec() { return std::get<CampaignSpec>(parse_campaign_spec(json::object())); }

// A path along I, D and G with steps 0 and 1 a quarter of each range apart.
PathDesign path_of(const CampaignSpec& spec) {
  PathDesign path;
  path.direction = "ascent";
  path.moving = {"I", "D", "G"};
  path.target = spec.target.mean_deg;
  for (int step = 0; step < 2; ++step) {
    PathPoint p;
    p.step = step;
    for (const auto& f : spec.factors) p.natural[f.symbol] = f.low + (0.25 + 0.25 * step) * (f.high - f.low);
    path.points.push_back(p);
  }
  return path;
}

TEST(SurfaceSizing, ReplicatesMakeThePredictionAsPreciseAsAsked) {
  const CampaignSpec spec = default_spec();
  // Box-Behnken, 3 factors, 5 centre points: the edge runs' factor is 0.75, so at sd 2.5 deg a
  // 1 deg SE takes 0.75 x 2.5^2 = 4.7 -> 5 replicates
  const StagePlan plan = plan_surface(spec, path_of(spec), 0, SeedNoise{2.5, 30, {"pilot", "sa"}});
  const auto design = plan.design.get<SurfaceDesign>();
  ASSERT_TRUE(design.sizing);
  EXPECT_NEAR(design.sizing->variance_factor, 0.75, 1e-9);
  EXPECT_EQ(design.sizing->replicates, 5);
  EXPECT_EQ(design.replicates, 5);
  EXPECT_LE(design.sizing->se_deg, spec.bb.prediction_se_deg);
  EXPECT_NEAR(design.sizing->se_deg, 2.5 * std::sqrt(0.75 / 5), 1e-9);
  EXPECT_FALSE(design.sizing->capped);
  ASSERT_EQ(plan.points.size(), 17u);
  std::set<std::int64_t> seeds;
  for (const auto& p : plan.points) {
    EXPECT_EQ(p.replicate_seeds.size(), 5u);
    seeds.insert(p.replicate_seeds.begin(), p.replicate_seeds.end());
  }
  EXPECT_EQ(seeds.size(), 17u * 5u);  // every run its own seed

  // quiet: one replicate is enough
  EXPECT_EQ(plan_surface(spec, path_of(spec), 0, SeedNoise{0.8, 30, {"pilot"}}).design.get<SurfaceDesign>().replicates,
            1);
}

TEST(SurfaceSizing, MaxRunsCapsAndSaysSo) {
  CampaignSpec spec = default_spec();
  spec.max_runs = 40;  // 2 replicates of 17 runs
  const auto design = plan_surface(spec, path_of(spec), 0, SeedNoise{2.5, 30, {}}).design.get<SurfaceDesign>();
  ASSERT_TRUE(design.sizing);
  EXPECT_EQ(design.replicates, 2);
  EXPECT_TRUE(design.sizing->capped);
  EXPECT_GT(design.sizing->se_deg, spec.bb.prediction_se_deg);
}

TEST(SurfaceSizing, WithoutNoiseOrWantedSeTheSpecsReplicates) {
  CampaignSpec spec = default_spec();
  spec.bb.replicates = 2;
  const auto unsized = plan_surface(spec, path_of(spec), 0).design.get<SurfaceDesign>();
  EXPECT_FALSE(unsized.sizing);
  EXPECT_EQ(unsized.replicates, 2);
  spec.bb.prediction_se_deg = 0;
  EXPECT_EQ(plan_surface(spec, path_of(spec), 0, SeedNoise{2.5, 30, {}}).design.get<SurfaceDesign>().replicates, 2);
  // a quiet campaign still runs at least plan.bb.replicates
  spec.bb.prediction_se_deg = 1.0;
  EXPECT_EQ(plan_surface(spec, path_of(spec), 0, SeedNoise{0.5, 30, {}}).design.get<SurfaceDesign>().replicates, 2);
}

store::StageRecord done_stage(const std::string& name, const json& analysis) {
  store::StageRecord s;
  s.name = name;
  s.state = store::to_string(store::StageState::done);
  s.analysis_json = analysis.dump();
  return s;
}

TEST(SurfaceSizing, TheNoiseIsPooledByDegreesOfFreedom) {
  PilotAnalysis pilot;
  pilot.response = {35.0, 1.0, 5, {}};  // 4 df
  ScreeningAnalysis unreplicated;
  unreplicated.regression = {{"std_dev", 9.0}, {"runs", 12}, {"r2", 0.5}};
  unreplicated.error_sd = 9.0;  // a residual of one replicate: model error, not noise
  unreplicated.error_df = 3;
  PathAnalysis path;
  for (int i = 0; i < 5; ++i) path.steps.push_back({i, {40.0, 2.0, 3, {}}, 0, 0, {}});  // 5 x 2 df
  const CampaignHistory history({done_stage("pilot", pilot), done_stage("pb", unreplicated), done_stage("sa", path)});
  const auto noise = pooled_seed_noise(history);
  ASSERT_TRUE(noise);
  EXPECT_EQ(noise->df, 14);
  EXPECT_NEAR(noise->sd_deg, std::sqrt((4 * 1.0 + 10 * 4.0) / 14), 1e-12);
  EXPECT_EQ(noise->sources, (std::vector<std::string>{"pilot", "sa"}));

  ScreeningAnalysis replicated = unreplicated;
  replicated.replicates = 3;
  replicated.error_sd = 2.0;
  replicated.error_df = 26;
  const auto with_pb = pooled_seed_noise(CampaignHistory({done_stage("pilot", pilot), done_stage("pb", replicated)}));
  ASSERT_TRUE(with_pb);
  EXPECT_EQ(with_pb->df, 30);
  EXPECT_NEAR(with_pb->sd_deg, std::sqrt((4 * 1.0 + 26 * 4.0) / 30), 1e-12);
  EXPECT_FALSE(pooled_seed_noise(CampaignHistory({done_stage("pb", unreplicated)})));
}

// The wiring: after the path check, the campaign's next stage is the surface sized on the noise of
// its history (the pilot's 4 df and the check's 2 x 2), and the event log says so; without a
// pilot (the quick preset's smoke test) the spec's replicates.
NextStage after_path_check(const CampaignSpec& spec) {
  PilotAnalysis pilot;
  pilot.response = {35.0, 2.5, 5, {}};
  PathAnalysis walked;
  walked.steps = {{0, {30.0, 0.0, 1, {}}, 30, 30, {}}, {1, {40.0, 0.0, 1, {}}, 10, 40, {}}};
  store::StageRecord sa = done_stage("sa", walked);
  sa.design_json = json(path_of(spec)).dump();
  PathCheckAnalysis check;
  check.steps = {{0, {31.0, 2.5, 3, {}}, 30, 30, {}}, {1, {41.0, 2.5, 3, {}}, 8, 40, {}}};
  check.chosen_step = 1;
  store::StageRecord sa_check = done_stage("sa_check", check);
  sa_check.design_json = json(PathCheckDesign{1, {0, 1}}).dump();
  const CampaignHistory history({done_stage("pilot", pilot), sa, sa_check});
  const Runs runs;
  const StageContext c{spec, history, history.stages().back(), runs, [] { return Measurements{}; }};
  return stage_definition(StageKind::path_check).next(c);
}

TEST(SurfaceSizing, ThePathCheckPlansTheSurfaceOnTheCampaignsNoise) {
  const NextStage next = after_path_check(default_spec());
  ASSERT_TRUE(next.plan);
  const auto design = next.plan->design.get<SurfaceDesign>();
  ASSERT_TRUE(design.sizing);
  EXPECT_EQ(design.sizing->noise.df, 8);
  EXPECT_NEAR(design.sizing->noise.sd_deg, 2.5, 1e-12);
  EXPECT_EQ(design.replicates, 5);  // 0.75 x 2.5^2 = 4.7
  ASSERT_TRUE(next.event);
  EXPECT_NE(next.event->find("5 replicates"), std::string::npos) << *next.event;

  CampaignSpec no_pilot = default_spec();
  no_pilot.pilot.replicates = 0;
  const NextStage unsized = after_path_check(no_pilot);
  ASSERT_TRUE(unsized.plan);
  EXPECT_FALSE(unsized.plan->design.get<SurfaceDesign>().sizing);
  EXPECT_EQ(unsized.plan->design.get<SurfaceDesign>().replicates, no_pilot.bb.replicates);
  EXPECT_FALSE(unsized.event);
}

// The surface's own noise decides a second round: where the pooled sd undersized it (a cohesive
// region scatters more than the screening's), bb_2 reruns the design with the replicates its pure
// error asks for, the first seeds the same (the cache serves them).
TEST(SurfaceSizing, ANoisierSurfaceRunsASecondRoundOnTheSameFirstSeeds) {
  CampaignSpec spec = default_spec();
  const PathDesign path = path_of(spec);
  const StagePlan first = plan_surface(spec, path, 0, SeedNoise{1.5, 40, {"pilot", "pb"}});
  const auto design = first.design.get<SurfaceDesign>();
  ASSERT_EQ(design.replicates, 2);  // 0.75 x 1.5^2 = 1.7
  SurfaceAnalysis noisy;
  noisy.pure_error = SeedNoise{2.5, 55, {"bb"}};  // SE 2.5 sqrt(0.75 / 2) = 1.53 at the edge runs
  const auto more = plan_more_surface_replicates(spec, path, design, noisy, 2);
  ASSERT_TRUE(more);
  EXPECT_EQ(stage_name(more->id), "bb_2");
  EXPECT_EQ(parse_stage_name("bb_2")->attempt, 2);
  const auto again = more->design.get<SurfaceDesign>();
  EXPECT_EQ(again.replicates, 5);
  EXPECT_EQ(again.sizing->noise.sources, (std::vector<std::string>{"bb"}));
  ASSERT_EQ(more->points.size(), first.points.size());
  for (std::size_t i = 0; i < first.points.size(); ++i) {
    EXPECT_EQ(more->points[i].params_json, first.points[i].params_json);
    ASSERT_EQ(more->points[i].replicate_seeds.size(), 5u);
    EXPECT_TRUE(std::equal(first.points[i].replicate_seeds.begin(), first.points[i].replicate_seeds.end(),
                           more->points[i].replicate_seeds.begin()));
  }

  SurfaceAnalysis quiet;
  quiet.pure_error = SeedNoise{1.0, 55, {"bb"}};  // SE 0.61: precise enough
  EXPECT_FALSE(plan_more_surface_replicates(spec, path, design, quiet, 2));
  EXPECT_FALSE(plan_more_surface_replicates(spec, path, design, noisy, 3));  // one extra round at most
  EXPECT_FALSE(plan_more_surface_replicates(spec, path, plan_surface(spec, path, 0).design.get<SurfaceDesign>(), noisy,
                                            2));  // unsized: the spec's replicates
  spec.max_runs = 34;                             // 2 replicates of 17 runs: no more allowed
  EXPECT_FALSE(plan_more_surface_replicates(spec, path, design, noisy, 2));
}

// The surface's runs as finished records: `truth` at each run's coded point plus a
// deterministic +-noise (a seed's share), so that the replicates have a pure error.
Runs finished_runs(const StagePlan& plan, double (*truth)(double, double, double), double noise_deg) {
  Runs runs;
  for (std::size_t i = 0; i < plan.points.size(); ++i) {
    const auto coded = json::parse(plan.points[i].coded_json);
    for (std::size_t r = 0; r < plan.points[i].replicate_seeds.size(); ++r) {
      store::RunRecord run;
      run.point_index = static_cast<int>(i);
      run.replicate = static_cast<int>(r);
      run.coded_json = plan.points[i].coded_json;
      run.status = store::to_string(store::RunState::done);
      const double e = noise_deg * ((r % 2 == 0 ? 1.0 : -1.0) * (1.0 + 0.3 * static_cast<double>(i % 3)));
      run.response = truth(coded["I"], coded["D"], coded["G"]) + e;
      runs.push_back(run);
    }
  }
  return runs;
}

double quadratic_truth(double i, double d, double g) { return 43.0 + 3.0 * i - 2.0 * d + g + 0.5 * i * i; }
// flat, then a step near the (+I, -D) corner: no quadratic follows it
double cliff_truth(double i, double d, double g) { return 42.0 + g + (i - d > 1.5 ? 8.0 : 0.0); }

TEST(SurfaceSizing, TheAnalysisReportsItsPureErrorTheSolutionsSeAndALackOfFit) {
  const CampaignSpec spec = default_spec();
  const StagePlan plan = plan_surface(spec, path_of(spec), 0, SeedNoise{2.0, 30, {"pilot"}});
  const auto design = plan.design.get<SurfaceDesign>();
  ASSERT_EQ(design.replicates, 3);  // 0.75 x 2^2 = 3
  const auto fitted = analyse_surface(spec, finished_runs(plan, quadratic_truth, 1.0), design);
  ASSERT_TRUE(fitted.analysis) << fitted.message;
  ASSERT_TRUE(fitted.analysis->pure_error);
  EXPECT_EQ(fitted.analysis->pure_error->df, 17 * 3 - 13);  // 51 runs at 13 distinct points (5 at the centre)
  ASSERT_FALSE(fitted.analysis->solutions.empty());
  const auto se = fitted.analysis->solutions.front().prediction_se_deg;
  ASSERT_TRUE(se);
  EXPECT_GT(*se, 0.0);
  EXPECT_LT(*se, 1.0);
  char first[64];
  std::snprintf(first, sizeof first, "the first predicted to +- %.2f deg", *se);
  EXPECT_NE(fitted.message.find(first), std::string::npos) << fitted.message;
  EXPECT_EQ(fitted.message.find("lack of fit"), std::string::npos) << fitted.message;

  const auto cliff = analyse_surface(spec, finished_runs(plan, cliff_truth, 0.5), design);
  ASSERT_TRUE(cliff.analysis) << cliff.message;
  EXPECT_NE(cliff.message.find("lack of fit p"), std::string::npos) << cliff.message;
}

}  // namespace
}  // namespace soilcal::service
