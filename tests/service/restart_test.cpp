// Restart safety with the real binary: kill -9 the server mid-campaign, start it again on the
// same database, and check the campaign finishes with every run recorded once: runs finished
// before the kill are never run again, runs in flight are run again.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <map>

#include "service_process.hpp"

namespace {
using nlohmann::json;
using namespace std::chrono_literals;
using soilcal::testing::free_port;
using soilcal::testing::get;
using soilcal::testing::start_server;

// Three factors, the smallest designs: 8 + 3 + (9 or 13) + 2 runs.
const char* kCampaign = R"({"name": "restart", "preset": "quick", "seed": 5,
  "factors": [{"parameter": "soil_soil_static_friction", "low": 0.3, "high": 0.9},
              {"parameter": "soil_soil_rolling_friction", "low": 0.1, "high": 0.3},
              {"parameter": "jkr_surface_energy_J_m2", "low": 0.1, "high": 1.0}],
  "plan": {"pb": {"runs": 8, "center_points": 0}, "sa": {"steps": 3, "replicates": 1, "step_coded": 1.0},
           "bb": {"center_points": 1}, "verify": {"replicates": 2, "max_attempts": 1}}})";

// The campaign cancelled while the server is killed: as cheap as a campaign gets.
const char* kOther =
    R"({"name": "cancelled at the kill", "preset": "quick", "plan": {"pb": {"runs": 8, "center_points": 0}},
  "factors": [{"parameter": "soil_soil_rolling_friction", "low": 0.1, "high": 0.3},
              {"parameter": "jkr_surface_energy_J_m2", "low": 0.1, "high": 1.0}]})";

TEST(Restart, KillNineMidCampaignLosesAndDuplicatesNothing) {
  const std::string db =
      (std::filesystem::temp_directory_path() / ("soilcal_restart_" + std::to_string(getpid()) + ".sqlite")).string();
  for (const char* s : {"", "-wal", "-shm"}) std::filesystem::remove(db + s);
  const int port = free_port();
  pid_t server = start_server(db, port);
  httplib::Client c("127.0.0.1", port);
  get(c, "/api/health");
  auto created = c.Post("/api/campaigns", kCampaign, "application/json");
  ASSERT_TRUE(created) << httplib::to_string(created.error());
  ASSERT_EQ(created->status, 201) << created->body;
  const std::string base = "/api/campaigns/" + std::to_string(json::parse(created->body)["id"].get<int>());

  // Wait until some runs are finished and others are in flight, then kill -9.
  std::map<std::int64_t, json> finished_before;
  std::vector<std::int64_t> in_flight;
  for (int i = 0; i < 3000; ++i) {
    const json pts = get(c, base + "/points")["points"];
    finished_before.clear();
    in_flight.clear();
    for (const auto& p : pts) {
      if (p["status"] == "done") finished_before[p["run_id"]] = p;
      if (p["status"] == "running" && p["progress"].get<double>() > 0.05) in_flight.push_back(p["run_id"]);
    }
    if (finished_before.size() >= 3 && !in_flight.empty()) break;
    std::this_thread::sleep_for(200ms);
  }
  ASSERT_GE(finished_before.size(), 3u);
  ASSERT_FALSE(in_flight.empty());
  // A second campaign whose cancel is in flight at the moment of the kill (issue 13): racing
  // the orchestrator's start of it, and the kill. An acknowledged cancel must survive it.
  auto other = c.Post("/api/campaigns", kOther, "application/json");
  ASSERT_EQ(other->status, 201) << other->body;
  const std::string other_base = "/api/campaigns/" + std::to_string(json::parse(other->body)["id"].get<int>());
  std::atomic<int> cancel_status{0};
  std::thread canceller([&] {
    httplib::Client cc("127.0.0.1", port);
    auto r = cc.Post((other_base + "/cancel").c_str(), "", "application/json");
    cancel_status = r ? r->status : -1;
  });
  std::this_thread::sleep_for(3ms);
  ::kill(server, SIGKILL);
  waitpid(server, nullptr, 0);
  canceller.join();

  server = start_server(db, port);
  {
    const json o = get(c, other_base);
    if (cancel_status == 200) {
      EXPECT_EQ(o["state"], "cancelled") << "the acknowledged cancel was undone by the restart";
    }
    if (o["state"] != "cancelled") {  // the cancel never reached the store: it can be made now
      auto again = c.Post((other_base + "/cancel").c_str(), "", "application/json");
      ASSERT_EQ(again->status, 200) << again->body;
    }
    std::this_thread::sleep_for(300ms);  // orchestrator passes after the restart
    EXPECT_EQ(get(c, other_base)["state"], "cancelled");
    for (const auto& p : get(c, other_base + "/points")["points"])
      EXPECT_TRUE(p["status"] != "queued" && p["status"] != "running")
          << "left in the cancelled campaign: " << p.dump();
  }
  json campaign;
  for (int i = 0; i < 6000; ++i) {  // up to 20 minutes
    campaign = get(c, base);
    if (campaign["state"] != "running" && campaign["state"] != "queued") break;
    std::this_thread::sleep_for(200ms);
  }
  const json pts = get(c, base + "/points")["points"];
  // Runs each stage's design calls for (the surface design depends on how many factors the
  // screening sent forward: a Box-Behnken for 3, a face-centred composite for 2).
  std::map<std::string, std::size_t> planned{{"pb", get(c, base + "/stages/pb")["design"]["runs"].size()},
                                             {"sa", get(c, base + "/stages/sa")["design"]["points"].size()},
                                             {"bb", get(c, base + "/stages/bb")["design"]["runs"].size()},
                                             {"verify", 2}};
  ::kill(server, SIGTERM);
  waitpid(server, nullptr, 0);
  ASSERT_EQ(campaign["state"], "done") << campaign.dump(2);

  EXPECT_EQ(pts.size(), planned["pb"] + planned["sa"] + planned["bb"] + planned["verify"]);  // no duplicates
  std::map<std::string, std::size_t> per_stage;
  for (const auto& p : pts) {
    ++per_stage[p["stage"]];
    EXPECT_TRUE(p["status"] == "done" || p["status"] == "failed") << p.dump();
    const auto id = p["run_id"].get<std::int64_t>();
    if (finished_before.count(id)) {  // never run again: same result, same attempt count
      EXPECT_EQ(p["response"], finished_before[id]["response"]);
      EXPECT_EQ(p["wall_s"], finished_before[id]["wall_s"]);
      EXPECT_EQ(p["attempts"], finished_before[id]["attempts"]);
    }
    if (std::find(in_flight.begin(), in_flight.end(), id) != in_flight.end()) {
      EXPECT_GE(p["attempts"].get<int>(), 2) << "run " << id << " was in flight and must have been run again";
    }
  }
  EXPECT_EQ(planned["pb"], 8u);
  EXPECT_EQ(planned["sa"], 3u);
  for (const auto& [stage, n] : planned) EXPECT_EQ(per_stage[stage], n) << stage;
  bool restarted_event = false;
  for (const auto& e : campaign["events"])
    restarted_event |= e["message"].get<std::string>().find("re-queued") != std::string::npos;
  EXPECT_TRUE(restarted_event) << "the restart is visible in the event log";
}

}  // namespace
