// A quick campaign entirely through Slurm: the orchestrator with a SlurmExecutor under the
// name "slurm", a campaign whose spec says execution.executor = "slurm", one array task killed
// with scancel mid-campaign and resubmitted. Long (22-26 quick AoR points and their retries on
// this machine's two cores, ~5 min): its own executable, run alone. Skips when there is no cluster.

#include <gtest/gtest.h>

#include <unistd.h>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "service/exec/slurm_executor.hpp"
#include "service/exec/thread_pool_executor.hpp"
#include "service/http/campaign_api.hpp"
#include "service/pipeline/orchestrator.hpp"
#include "store/campaign_store.hpp"
#include "store/schema.hpp"

namespace soilcal::service {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

std::string ask_cluster() {
  const CommandOutput r = run_command({"sinfo", "-h", "-o", "%T"}, 15);
  if (r.status == 127) return "sinfo is not on PATH (start a cluster with scripts/slurm_ci.sh start)";
  if (r.status != 0) return "the Slurm cluster does not answer: " + r.err;
  for (const char* s : {"idle", "mix", "alloc"})
    if (r.out.find(s) != std::string::npos) return {};
  return "no Slurm node is up (sinfo says: " + r.out + ")";
}

/// Asked once per test program (a cluster that does not answer takes sinfo ~9 s to say so).
std::string cluster_unavailable() {
  static const std::string why = ask_cluster();
  return why;
}

// Three factors, the smallest designs: 8 + 3 + 13 (or 9 with two factors left) + 2 runs.
const char* kCampaign = R"({"name": "slurm", "preset": "quick", "seed": 5,
  "factors": [{"parameter": "soil_soil_static_friction", "low": 0.3, "high": 0.9},
              {"parameter": "soil_soil_rolling_friction", "low": 0.1, "high": 0.3},
              {"parameter": "jkr_surface_energy_J_m2", "low": 0.1, "high": 1.0}],
  "plan": {"pb": {"runs": 8, "center_points": 0}, "sa": {"steps": 3, "replicates": 1, "step_coded": 1.0},
           "bb": {"center_points": 1}, "verify": {"replicates": 2, "max_attempts": 1}},
  "execution": {"executor": "slurm", "time_limit_s": 600, "retries": 2}})";

TEST(SlurmCampaign, QuickCampaignRunsEntirelyOnSlurmAndSurvivesAScancel) {
  if (const std::string why = cluster_unavailable(); !why.empty()) GTEST_SKIP() << why;
  const fs::path root = fs::temp_directory_path() / ("soilcal-slurm-campaign-" + std::to_string(getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  struct CleanUp {  // kept for a look when the test failed
    fs::path dir;
    ~CleanUp() {
      if (!::testing::Test::HasFailure()) fs::remove_all(dir);
    }
  } const cleanup{root};
  const std::string db = (root / "soilcal.sqlite").string();
  const std::string name = "soilcal-test-campaign";

  SlurmOptions o;
  o.work_dir = (root / "work").string();
  o.binary = SOILCAL_BINARY;
  o.time_limit = "00:10:00";
  o.mem = "500M";
  o.poll_interval_s = 1;
  o.lost_grace_s = 2;
  o.job_name = name;
  SlurmExecutor slurm(o);
  ThreadPoolExecutor local(1);
  Orchestrator orchestrator(db, {{"local", &local}, {"slurm", &slurm}});
  CampaignApi api(
      db, [&] { orchestrator.wake(); }, 2);
  ApiRequest req;
  req.method = "POST";
  req.path = "/api/campaigns";
  req.body = kCampaign;
  const ApiResponse created = api.create_campaign(req);
  ASSERT_EQ(created.status, 201) << created.body.dump();
  const auto id = created.body.at("id").get<std::int64_t>();
  const auto t0 = Clock::now();
  orchestrator.start();

  store::Database conn = store::open_store(db);
  store::CampaignStore store(conn);
  std::string killed;  // the array task we scancel once it runs
  std::string state;
  while (Clock::now() - t0 < std::chrono::minutes(20)) {
    state = store.campaign(id)->state;
    if (state != "queued" && state != "running") break;
    if (killed.empty()) {
      const CommandOutput q = run_command({"squeue", "-h", "-r", "-n", name, "-t", "RUNNING", "-o", "%i"}, 15);
      std::istringstream in(q.out);
      std::string task;
      if (std::getline(in, task) && !task.empty() && Clock::now() - t0 > std::chrono::seconds(5)) {
        const CommandOutput c = run_command({"scancel", task}, 15);
        EXPECT_EQ(c.status, 0) << c.err;
        killed = task;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  orchestrator.stop();
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const auto c = store.campaign(id);
  ASSERT_EQ(c->state, "done") << c->error.value_or("");
  ASSERT_FALSE(killed.empty()) << "no task was seen running";

  // The run whose task was killed: its log names its key, c<campaign>-r<run>-s<seed>.
  std::ifstream log(fs::path(o.work_dir) / "logs" / (killed + ".out"));
  std::stringstream log_text;
  log_text << log.rdbuf();
  const auto at = log_text.str().find("-r");
  ASSERT_NE(at, std::string::npos) << log_text.str();
  const std::int64_t killed_run = std::stoll(log_text.str().substr(at + 2));

  // Every planned run exists and ended (how many depends on the screening: 2 or 3 factors go on).
  const auto runs = store.runs_of_campaign(id);
  EXPECT_GE(runs.size(), 20u);
  std::map<std::string, int> per_stage;
  int done = 0, attempts = 0;
  for (const auto& r : runs) {
    EXPECT_TRUE(r.status == "done" || r.status == "failed") << r.id << " " << r.status;
    ++per_stage[r.stage_name];
    done += r.status == "done";
    attempts += r.attempts;
    if (r.error) {
      EXPECT_EQ(r.error->find("slurm task"), std::string::npos) << "run " << r.id << ": " << *r.error;
    }
    if (r.id == killed_run) {
      // Resubmitted by the executor, not retried by the orchestrator: one attempt, same seed.
      EXPECT_EQ(r.status, "done") << r.error.value_or("");
      EXPECT_EQ(r.attempts, 1);
    }
  }
  for (const char* stage : {"pb", "sa", "bb", "verify"}) EXPECT_GT(per_stage[stage], 0) << stage;
  EXPECT_GE(done, 16);
  EXPECT_GE(slurm.resubmitted(), 1) << killed << " was not resubmitted";
  // Runs go in arrays per dispatch (a stage's points together): fewer arrays than attempts.
  EXPECT_LT(slurm.sbatch_calls(), attempts);
  EXPECT_EQ(local.in_flight(), 0);
  std::cout << "[ timing ] quick campaign on Slurm, " << runs.size() << " runs (" << attempts << " attempts), "
            << killed << " scancelled: " << wall << " s, " << slurm.sbatch_calls() << " arrays, " << slurm.resubmitted()
            << " resubmitted, " << done << " runs done\n";
}

}  // namespace
}  // namespace soilcal::service
