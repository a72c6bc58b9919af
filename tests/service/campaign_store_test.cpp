// The campaign store on a real SQLite file: the transitions the orchestrator relies on.
#include <gtest/gtest.h>

#include <filesystem>

#include "store/campaign_store.hpp"
#include "store/schema.hpp"

namespace soilcal::store {
namespace {

std::string fresh(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() / ("soilcal_cs_" + name + ".sqlite");
  for (const char* s : {"", "-wal", "-shm"}) std::filesystem::remove(p.string() + s);
  return p.string();
}

TEST(CampaignStore, RunLifecycleRecordsEachResultOnce) {
  Database db = open_store(fresh("life"));
  CampaignStore s(db);
  const auto id = s.create_campaign("c", "{}");
  s.set_campaign_state(id, "running", std::nullopt);
  const auto stage = s.create_stage(id, "pb", "{}", {{"{\"A\":1}", "{}", {11, 12}}, {"{\"A\":-1}", "{}", {13}}});
  EXPECT_EQ(s.run_counts(id).queued, 3);
  auto queued = s.queued_runs(10);
  ASSERT_EQ(queued.size(), 3u);
  EXPECT_EQ(queued[0].seed, 11);
  EXPECT_EQ(queued[0].stage_name, "pb");
  EXPECT_TRUE(s.start_run(queued[0].id));
  EXPECT_FALSE(s.start_run(queued[0].id));  // already running
  EXPECT_TRUE(s.finish_run(queued[0].id, 44.0, "{}", 1.5));
  EXPECT_FALSE(s.finish_run(queued[0].id, 45.0, "{}", 1.5));  // never recorded twice
  EXPECT_EQ(*s.run(queued[0].id)->response, 44.0);

  // A failure is retried with a new seed, then given up.
  EXPECT_TRUE(s.start_run(queued[1].id));
  EXPECT_EQ(s.fail_run(queued[1].id, "diverged", 99, 1), "queued");
  EXPECT_EQ(s.run(queued[1].id)->seed, 99);
  EXPECT_TRUE(s.start_run(queued[1].id));
  EXPECT_EQ(s.fail_run(queued[1].id, "diverged again", 100, 1), "failed");

  // A crash leaves a run 'running': a restart queues it again.
  EXPECT_TRUE(s.start_run(queued[2].id));
  EXPECT_EQ(s.requeue_in_flight(), 1);
  EXPECT_EQ(s.run(queued[2].id)->status, "queued");
  const RunCounts c = s.run_counts(id, stage);
  EXPECT_EQ(c.done, 1);
  EXPECT_EQ(c.failed, 1);
  EXPECT_EQ(c.queued, 1);
  EXPECT_EQ(s.cancel_runs(id), 1);
  EXPECT_NEAR(*s.mean_run_wall_s(id), 1.5, 1e-12);
  // One stage name per campaign.
  EXPECT_THROW(s.create_stage(id, "pb", "{}", {}), DatabaseError);
  EXPECT_TRUE(s.delete_campaign(id));
  EXPECT_FALSE(s.campaign(id).has_value());
  EXPECT_TRUE(s.runs_of_campaign(id).empty());  // cascaded
}

TEST(CampaignStore, IdenticalRunIsFoundAcrossCampaignsOnlyForTheSameParametersTestAndSeed) {
  Database db = open_store(fresh("twin"));
  CampaignStore s(db);
  const std::string test = R"({"normal_stress_kPa":100.0,"preset":"quick","rig":"shear"})";
  const auto a = s.create_campaign("a", "{}"), b = s.create_campaign("b", "{}");
  s.set_campaign_state(a, "running", std::nullopt);
  s.set_campaign_state(b, "running", std::nullopt);
  s.create_stage(a, "ds", "{}", {{"{}", R"({"mu":0.5})", {7}, test}});
  s.create_stage(
      b, "ds", "{}",
      {{"{}", R"({"mu":0.5})", {7, 8}, test}, {"{}", R"({"mu":0.6})", {7}, test}, {"{}", R"({"mu":0.5})", {7}, "{}"}});
  const auto runs_a = s.runs_of_campaign(a), runs_b = s.runs_of_campaign(b);
  ASSERT_EQ(runs_b.size(), 4u);
  EXPECT_FALSE(s.identical_run(runs_b[0]));  // the twin in campaign a is still queued
  ASSERT_TRUE(s.start_run(runs_a[0].id));
  ASSERT_EQ(s.identical_run(runs_b[0])->status, "running");
  ASSERT_TRUE(s.finish_run(runs_a[0].id, 51.5, R"({"peak_shear_kPa":51.5})", 9.0));
  const auto twin = s.identical_run(runs_b[0]);
  ASSERT_TRUE(twin);
  EXPECT_EQ(twin->id, runs_a[0].id);
  EXPECT_EQ(*twin->response, 51.5);
  EXPECT_FALSE(s.identical_run(runs_b[1]));  // another seed
  EXPECT_FALSE(s.identical_run(runs_b[2]));  // other parameters
  EXPECT_FALSE(s.identical_run(runs_b[3]));  // the campaign's own test ('{}'): only within the campaign

  // within one campaign '{}' is one test: a second round's first seeds are the first round's
  s.create_stage(a, "pb", "{}", {{"{}", R"({"mu":0.5})", {7}, "{}"}});
  s.create_stage(a, "pb_2", "{}", {{"{}", R"({"mu":0.5})", {7, 9}, "{}"}});
  const auto round_a = s.runs_of_campaign(a);
  ASSERT_EQ(round_a.size(), 4u);              // ds, pb, pb_2 x 2
  EXPECT_FALSE(s.identical_run(round_a[2]));  // pb's run is still queued
  ASSERT_TRUE(s.start_run(round_a[1].id));
  ASSERT_TRUE(s.finish_run(round_a[1].id, 40.5, "{}", 5.0));
  const auto first = s.identical_run(round_a[2]);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->id, round_a[1].id);
  EXPECT_FALSE(s.identical_run(round_a[3]));  // the new seed
  EXPECT_FALSE(s.identical_run(runs_b[3]));   // campaign b's own test is not a's
}

namespace states {

// The state machine of states.hpp is the one the SQL CHECK constraints enforce.
TEST(CampaignStates, TheNamesAreExactlyTheOnesTheSchemaAccepts) {
  Database db = open_store(fresh("names"));
  CampaignStore s(db);
  const auto id = s.create_campaign("c", "{}");
  for (const auto name : kStateNames)
    EXPECT_NO_THROW(db.prepare("UPDATE campaigns SET state = :s WHERE id = :id")
                        .bind(":s", std::string(name))
                        .bind(":id", id)
                        .run());
  EXPECT_THROW(db.prepare("UPDATE campaigns SET state = 'paused' WHERE id = :id").bind(":id", id).run(), DatabaseError);
  for (std::size_t i = 0; i < kStateNames.size(); ++i) {
    EXPECT_EQ(to_string(static_cast<CampaignState>(i)), kStateNames[i]);
    EXPECT_EQ(state_named<RunState>(kStateNames[i]), static_cast<RunState>(i));
  }
  EXPECT_FALSE(state_named<CampaignState>("paused"));
}

TEST(CampaignStates, ATerminalStateIsNeverLeftExceptDoneForValidation) {
  Database db = open_store(fresh("terminal"));
  CampaignStore s(db);
  const auto id = s.create_campaign("c", "{}");
  EXPECT_TRUE(s.transition_campaign(id, CampaignState::running, std::nullopt).applied);
  const auto stage = s.create_stage(id, "pb", "{}", {{"{}", "{}", {1, 2, 3}}});
  ASSERT_TRUE(stage);
  ASSERT_TRUE(s.start_run(s.queued_runs(1).at(0).id));
  const auto cancel = s.transition_campaign(id, CampaignState::cancelled, std::string("pb"));
  EXPECT_TRUE(cancel.applied);
  EXPECT_EQ(cancel.runs_ended, 3);  // the running one and both queued ones
  EXPECT_EQ(s.run_counts(id).cancelled, 3);
  for (const auto to : {CampaignState::running, CampaignState::failed, CampaignState::done, CampaignState::queued}) {
    const auto t = s.transition_campaign(id, to, std::nullopt, std::string("late"), std::string("{\"x\":1}"));
    EXPECT_FALSE(t.applied) << to_string(to);
    EXPECT_EQ(t.from, CampaignState::cancelled);
  }
  EXPECT_EQ(s.campaign(id)->state, "cancelled");
  EXPECT_FALSE(s.campaign(id)->result_json);
  EXPECT_FALSE(s.create_stage(id, "sa", "{}", {{"{}", "{}", {4}}}));  // a cancelled campaign gets no new runs
  EXPECT_EQ(s.run_counts(id).queued, 0);

  const auto other = s.create_campaign("d", "{}");
  s.set_campaign_state(other, "running", std::nullopt);
  EXPECT_TRUE(s.transition_campaign(other, CampaignState::done, std::nullopt, std::nullopt, std::string("{}")).applied);
  EXPECT_TRUE(s.transition_campaign(other, CampaignState::running, std::nullopt).applied);  // measurements arrived
  EXPECT_FALSE(s.transition_campaign(other, CampaignState::queued, std::nullopt).applied);
  EXPECT_FALSE(s.transition_campaign(9999, CampaignState::cancelled, std::nullopt).from);  // no such campaign
}

TEST(CampaignStates, WritesForADeletedCampaignAreNoOpsNotForeignKeyErrors) {
  Database db = open_store(fresh("deleted"));
  CampaignStore s(db);
  const auto id = s.create_campaign("c", "{}");
  EXPECT_TRUE(s.delete_campaign(id));
  EXPECT_NO_THROW(s.add_event(id, "state", "late"));
  EXPECT_FALSE(s.set_campaign_state(id, "running", std::nullopt));
  EXPECT_FALSE(s.create_stage(id, "pb", "{}", {{"{}", "{}", {1}}}));
}

// A database written before migration 3 (ids without AUTOINCREMENT) keeps its data, and after
// it no id is given twice, not even the highest one after its row is deleted.
TEST(CampaignStates, IdsAreNeverReusedAfterTheMigrationOfAnOldDatabase) {
  const std::string path = fresh("old_schema");
  std::int64_t old_campaign = 0, old_run = 0;
  {
    Database db(path);
    const auto& all = schema_migrations();
    db.migrate({all[0], all[1]});  // the schema as version 2 left it
    ASSERT_EQ(db.user_version(), 2);
    CampaignStore s(db);
    old_campaign = s.create_campaign("old", "{\"seed\": 1}");
    s.set_campaign_state(old_campaign, "running", std::nullopt);
    s.create_stage(old_campaign, "pb", "{}", {{"{}", "{}", {7, 8}}});
    old_run = s.runs_of_campaign(old_campaign).back().id;
    s.add_event(old_campaign, "note", "before the migration");
  }
  Database db = open_store(path);
  EXPECT_EQ(db.user_version(), static_cast<int>(schema_migrations().size()));
  CampaignStore s(db);
  ASSERT_TRUE(s.campaign(old_campaign));
  EXPECT_EQ(s.campaign(old_campaign)->spec_json, "{\"seed\": 1}");
  EXPECT_EQ(s.runs_of_campaign(old_campaign).size(), 2u);
  EXPECT_EQ(s.run(old_run)->seed, 8);
  EXPECT_EQ(s.events(old_campaign).front().message, "before the migration");
  EXPECT_EQ(s.stages(old_campaign).size(), 1u);
  // Foreign keys still hold after the rebuild: deleting cascades.
  const auto newer = s.create_campaign("new", "{}");
  EXPECT_GT(newer, old_campaign);
  s.set_campaign_state(newer, "running", std::nullopt);
  s.create_stage(newer, "pb", "{}", {{"{}", "{}", {9}}});
  const auto newest_run = s.runs_of_campaign(newer).back().id;
  EXPECT_GT(newest_run, old_run);
  EXPECT_TRUE(s.delete_campaign(newer));
  EXPECT_TRUE(s.runs_of_campaign(newer).empty());
  const auto again = s.create_campaign("again", "{}");
  EXPECT_GT(again, newer);  // the deleted id is not given again
  s.set_campaign_state(again, "running", std::nullopt);
  s.create_stage(again, "pb", "{}", {{"{}", "{}", {10}}});
  EXPECT_GT(s.runs_of_campaign(again).back().id, newest_run);
  EXPECT_THROW(
      db.prepare("INSERT INTO runs (campaign_id, point_id, replicate, seed, status) VALUES (424242, 1, 5, 1, 'queued')")
          .run(),
      DatabaseError);  // foreign keys are on again
}

}  // namespace states
}  // namespace
}  // namespace soilcal::store
