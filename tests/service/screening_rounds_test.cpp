// The screening's error term and its rounds (issue 14): a main-effects model that lacks fit is
// tested against the pure error, and a screening whose detectable effect exceeds plan.pb.detectable_deg
// runs again with the replicates its own error asks for (pb_2), on the same first seeds.
#include <gtest/gtest.h>

#include <random>

#include "doe/power.hpp"
#include "service/json/analysis_json.hpp"
#include "service/pipeline/stage_registry.hpp"

namespace soilcal::service {
namespace {
using nlohmann::json;

CampaignSpec defaults() {
  const auto parsed = parse_campaign_spec(json::object());
  EXPECT_TRUE(std::holds_alternative<CampaignSpec>(parsed));
  return std::get<CampaignSpec>(parsed);
}

// Runs of `plan` with responses 40 + 10 x_I + interaction x_I x_D + noise (sd `noise_deg`).
std::vector<store::RunRecord> runs_of(const StagePlan& plan, double interaction, double noise_deg, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_deg);
  std::vector<store::RunRecord> runs;
  for (std::size_t p = 0; p < plan.points.size(); ++p) {
    const json coded = json::parse(plan.points[p].coded_json);
    const double i = coded.at("I").get<double>(), d = coded.at("D").get<double>();
    for (std::size_t r = 0; r < plan.points[p].replicate_seeds.size(); ++r) {
      store::RunRecord run;
      run.id = static_cast<std::int64_t>(runs.size() + 1);
      run.point_index = static_cast<int>(p);
      run.replicate = static_cast<int>(r);
      run.seed = plan.points[p].replicate_seeds[r];
      run.status = store::to_string(store::RunState::done);
      run.response = 40.0 + 10.0 * i + interaction * i * d + noise(rng);
      run.coded_json = plan.points[p].coded_json;
      run.params_json = plan.points[p].params_json;
      runs.push_back(run);
    }
  }
  return runs;
}

NextStage next_after(const CampaignSpec& spec, const StagePlan& plan, const std::vector<store::RunRecord>& runs,
                     const ScreeningAnalysis& a) {
  store::StageRecord stage;
  stage.name = stage_name(plan.id);
  stage.state = store::to_string(store::StageState::done);
  stage.design_json = plan.design.dump();
  stage.analysis_json = json(a).dump();
  const CampaignHistory history({stage});
  const StageContext context{spec, history, stage, runs, [] { return Measurements{}; }};
  return stage_definition(stage).next(context);
}

TEST(ScreeningRounds, AModelThatLacksFitIsTestedAgainstThePureError) {
  const CampaignSpec spec = defaults();
  const StagePlan pb = plan_screening(spec, 2);
  const auto runs = runs_of(pb, 8.0, 1.0, 1);  // an I x D interaction the main effects cannot hold
  const auto a = analyse_screening(spec, runs);
  ASSERT_TRUE(a.analysis) << a.message;
  EXPECT_EQ(a.analysis->error_term, "pure_error");
  ASSERT_TRUE(a.analysis->lack_of_fit_p);
  EXPECT_LT(*a.analysis->lack_of_fit_p, spec.pb.alpha);
  EXPECT_EQ(a.analysis->error_df, 12 * (2 - 1));  // the factorial points' replicates (the centre is apart)
  EXPECT_NEAR(a.analysis->error_sd, 1.0, 0.5);
  EXPECT_GT(a.analysis->residual_sd, 2 * a.analysis->error_sd);
  EXPECT_EQ(a.analysis->replicates, 2);
  EXPECT_EQ(a.analysis->effects.front().symbol, "I");
  EXPECT_NEAR(*a.analysis->detectable_effect_deg,
              doe::minimum_detectable_effect(a.analysis->error_sd, 24, 12, spec.pb.alpha, 0.8), 1e-9);
  // the stored analysis reads back with its error term
  const auto back = json(*a.analysis).get<ScreeningAnalysis>();
  EXPECT_EQ(back.error_term, "pure_error");
  EXPECT_EQ(back.error_df, 12);
  // a model that fits is tested against its residual (more df)
  const auto fits = analyse_screening(spec, runs_of(pb, 0.0, 1.0, 2));
  ASSERT_TRUE(fits.analysis) << fits.message;
  EXPECT_EQ(fits.analysis->error_term, "residual");
  EXPECT_EQ(fits.analysis->error_df, 24 - 10);
}

TEST(ScreeningRounds, TooFewReplicatesForTheWantedEffectRunAnotherRoundOnTheSameFirstSeeds) {
  const CampaignSpec spec = defaults();
  const StagePlan pb = plan_screening(spec, 2);
  const auto runs = runs_of(pb, 0.0, 2.5, 3);
  const auto a = analyse_screening(spec, runs);
  ASSERT_TRUE(a.analysis) << a.message;
  ASSERT_GT(*a.analysis->detectable_effect_deg, spec.pb.detectable_deg);
  const NextStage next = next_after(spec, pb, runs, *a.analysis);
  ASSERT_TRUE(next.plan);
  EXPECT_EQ(stage_name(next.plan->id), "pb_2");
  ASSERT_TRUE(next.event);
  EXPECT_NE(next.event->find("pb_2"), std::string::npos) << *next.event;
  const std::size_t replicates = next.plan->points[0].replicate_seeds.size();
  EXPECT_EQ(replicates, static_cast<std::size_t>(size_screening(spec, a.analysis->error_sd).replicates));
  EXPECT_GT(replicates, 2u);
  for (std::size_t p = 0; p < pb.points.size(); ++p) {
    EXPECT_EQ(next.plan->points[p].params_json, pb.points[p].params_json);
    EXPECT_EQ(next.plan->points[p].replicate_seeds[0], pb.points[p].replicate_seeds[0]);  // the cache serves them
    EXPECT_EQ(next.plan->points[p].replicate_seeds[1], pb.points[p].replicate_seeds[1]);
  }
  // With those replicates it detects the wanted effect, and the path follows.
  const auto more = runs_of(*next.plan, 0.0, 2.5, 4);
  const auto b = analyse_screening(spec, more);
  ASSERT_TRUE(b.analysis) << b.message;
  EXPECT_LE(*b.analysis->detectable_effect_deg, spec.pb.detectable_deg * 1.2);
  ScreeningAnalysis enough = *b.analysis;
  enough.detectable_effect_deg = spec.pb.detectable_deg;
  EXPECT_EQ(next_after(spec, *next.plan, more, enough).plan->id.kind, StageKind::path);
}

// Runs whose column stood (the rig's column_stands) are counted and named in the note.
TEST(ScreeningRounds, StandingColumnsAreCountedAndSaid) {
  const CampaignSpec spec = defaults();
  const StagePlan pb = plan_screening(spec, 2);
  auto runs = runs_of(pb, 0.0, 1.0, 5);
  int flagged = 0;
  for (auto& r : runs)
    if (r.point_index == 4) {
      r.result_json = json{{"column_stands", true}, {"response_deg", 77.0}}.dump();
      ++flagged;
    } else {
      r.result_json = json{{"column_stands", false}}.dump();
    }
  const auto a = analyse_screening(spec, runs);
  ASSERT_TRUE(a.analysis) << a.message;
  EXPECT_EQ(a.analysis->standing_columns, flagged);
  EXPECT_EQ(flagged, 2);
  EXPECT_NE(a.message.find("2 runs kept the column standing"), std::string::npos) << a.message;
  ASSERT_TRUE(a.analysis->note);
  EXPECT_NE(a.analysis->note->find("column standing"), std::string::npos);
  EXPECT_EQ(json(*a.analysis).get<ScreeningAnalysis>().standing_columns, 2);
}

TEST(ScreeningRounds, NoRoundBeyondTheRunCapOrTheThird) {
  CampaignSpec spec = defaults();
  ScreeningAnalysis a;
  a.detectable_effect_deg = 9.0;
  a.error_sd = 3.6;
  a.replicates = 2;
  ASSERT_TRUE(plan_more_screening_replicates(spec, a, 2));
  EXPECT_FALSE(plan_more_screening_replicates(spec, a, 4));
  spec.max_runs = 2 * (spec.pb.runs + spec.pb.center_points);  // room for the 2 replicates it had
  EXPECT_FALSE(plan_more_screening_replicates(spec, a, 2));
  CampaignSpec no_pilot = defaults();  // the quick preset's smoke test: the spec's replicates stay
  no_pilot.pilot.replicates = 0;
  EXPECT_FALSE(plan_more_screening_replicates(no_pilot, a, 2));
  a.detectable_effect_deg = 1.5;
  EXPECT_FALSE(plan_more_screening_replicates(defaults(), a, 2));
}

}  // namespace
}  // namespace soilcal::service
