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
  s.create_stage(b, "ds", "{}", {{"{}", R"({"mu":0.5})", {7, 8}, test}, {"{}", R"({"mu":0.6})", {7}, test},
                                 {"{}", R"({"mu":0.5})", {7}, "{}"}});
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
  EXPECT_FALSE(s.identical_run(runs_b[3]));  // the campaign's own test ('{}'): never cached
}

}  // namespace
}  // namespace soilcal::store
