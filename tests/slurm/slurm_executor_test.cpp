// SlurmExecutor against real Slurm daemons (scripts/slurm_ci.sh start). Tests that need the
// cluster skip, with the reason, when sinfo is not on PATH or the cluster does not answer; the
// ones at the top need no cluster (no squeue or sbatch is called for them).

#include <gtest/gtest.h>

#include <unistd.h>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include <cstdlib>

#include "core/rigs/aor_rig.hpp"
#include "service/exec/slurm_executor.hpp"
#include "service/exec/thread_pool_executor.hpp"
#include "service/json/rig_json.hpp"

namespace soilcal::service {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

std::string fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("soilcal-slurm-" + name + "-" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

/// Removes a test's work dir when the test passed (kept for a look when it failed).
struct CleanUp {
  std::string dir;
  ~CleanUp() {
    if (!::testing::Test::HasFailure()) fs::remove_all(dir);
  }
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

PointJob quick_job(std::int64_t run_id, std::uint64_t seed, std::int64_t campaign_id = 7) {
  PointJob j;
  j.run_id = run_id;
  j.campaign_id = campaign_id;
  j.rig = "aor";
  j.preset = "quick";
  j.parameters = to_json(core::SoilParameters{});  // the complete set, Table 6 values
  j.seed = seed;
  j.time_limit_s = 600;
  return j;
}

SlurmOptions options_for(const std::string& dir, const std::string& job_name) {
  SlurmOptions o;
  o.work_dir = dir;
  o.binary = SOILCAL_BINARY;
  o.time_limit = "00:10:00";
  o.cpus_per_task = 1;
  o.mem = "500M";
  o.max_parallel = 2;
  o.poll_interval_s = 0.5;
  o.lost_grace_s = 1.5;
  o.max_resubmits = 2;
  o.job_name = job_name;
  return o;
}

/// Why the cluster cannot be used, or empty when sinfo answers with a usable node.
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

#define REQUIRE_CLUSTER()                          \
  do {                                             \
    const std::string why = cluster_unavailable(); \
    if (!why.empty()) GTEST_SKIP() << why;         \
  } while (0)

/// Takes results until `n` arrived or `timeout_s` passed.
std::vector<PointResult> wait_results(Executor& e, std::size_t n, double timeout_s) {
  std::vector<PointResult> all;
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (all.size() < n && Clock::now() < end) {
    e.take_progress();
    for (auto& r : e.take_results()) all.push_back(std::move(r));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return all;
}

std::string squeue_state(const std::string& task) {
  const CommandOutput r = run_command({"squeue", "-h", "-r", "-j", task, "-o", "%T"}, 15);
  std::string s = r.out;
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

/// Array job ids in squeue (any state) with this job name.
std::set<std::string> arrays_named(const std::string& name) {
  const CommandOutput r = run_command({"squeue", "-h", "-r", "-t", "all", "-n", name, "-o", "%F"}, 15);
  std::set<std::string> ids;
  std::istringstream in(r.out);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) ids.insert(line);
  return ids;
}

/// The result without what differs between two runs of the same simulation (the wall time).
json comparable(json result) {
  result.erase("wall_s");
  return result;
}

// ---------------------------------------------------------------------------------------------
// Without a cluster

// run_command (service/exec/subprocess.hpp) is tested in tests/service/subprocess_test.cpp.

TEST(SlurmOptionsTest, RejectsIncompleteOptions) {
  const std::string dir = fresh_dir("options");
  const CleanUp cleanup{dir};
  SlurmOptions o = options_for(dir, "soilcal-test-options");
  o.background = false;
  SlurmOptions no_dir = o;
  no_dir.work_dir.clear();
  EXPECT_THROW(SlurmExecutor{no_dir}, std::invalid_argument);
  SlurmOptions no_binary = o;
  no_binary.binary = "/nonexistent/soilcal";
  EXPECT_THROW(SlurmExecutor{no_binary}, std::invalid_argument);
  SlurmOptions bad_batch = o;
  bad_batch.max_batch = 0;
  EXPECT_THROW(SlurmExecutor{bad_batch}, std::invalid_argument);
}

TEST(SlurmExecutorOffline, ResultFileOfTheSameSpecIsTakenWithoutSubmitting) {
  const std::string dir = fresh_dir("offline-result");
  const CleanUp cleanup{dir};
  SlurmOptions o = options_for(dir, "soilcal-test-offline");
  o.background = false;
  SlurmExecutor e(o);
  const PointJob job = quick_job(5, 99);
  const std::string key = e.key_of(job);
  EXPECT_EQ(key, "c7-r5-s99");
  // What a task of an earlier service wrote before that service stopped.
  std::ofstream(e.path_of(key, ".json")) << to_json(job).dump(2) << "\n";
  PointResult earlier;
  earlier.run_id = 5;
  earlier.ok = true;
  earlier.response = 41.5;
  std::ofstream(e.path_of(key, ".result.json")) << to_json(earlier).dump();
  e.submit(job);
  EXPECT_EQ(e.in_flight(), 1);
  const auto results = wait_results(e, 1, 10);
  ASSERT_EQ(results.size(), 1u);
  EXPECT_TRUE(results[0].ok);
  EXPECT_EQ(results[0].response, 41.5);
  EXPECT_EQ(e.sbatch_calls(), 0);
  EXPECT_EQ(e.reattached(), 1);
  EXPECT_EQ(e.in_flight(), 0);
}

TEST(SlurmExecutorOffline, CancelBeforeSubmissionNeedsNoSlurm) {
  const std::string dir = fresh_dir("offline-cancel");
  const CleanUp cleanup{dir};
  SlurmOptions o = options_for(dir, "soilcal-test-offline");
  o.background = false;
  SlurmExecutor e(o);
  e.submit(quick_job(1, 1));
  e.cancel(1);
  const auto results = wait_results(e, 1, 10);
  ASSERT_EQ(results.size(), 1u);
  EXPECT_FALSE(results[0].ok);
  EXPECT_EQ(results[0].error, "cancelled");
  EXPECT_EQ(e.sbatch_calls(), 0);
}

/// Puts stand-ins for sbatch and squeue first on PATH for the life of the object: sbatch records
/// its arguments (one line per call) in DIR/sbatch.calls and answers with array job 4242.
class FakeSlurm {
 public:
  explicit FakeSlurm(const std::string& dir, const std::string& sbatch_answer = "echo '4242;cluster'",
                     const std::string& squeue_answer = "exit 0")
      : bin_(fs::path(dir) / "fake-bin"), old_path_(std::getenv("PATH")) {
    fs::create_directories(bin_);
    std::ofstream(bin_ / "sbatch") << "#!/bin/sh\necho \"$@\" >> " << (fs::path(dir) / "sbatch.calls").string() << "\n"
                                   << sbatch_answer << "\n";
    std::ofstream(bin_ / "squeue") << "#!/bin/sh\n" << squeue_answer << "\n";
    fs::permissions(bin_ / "sbatch", fs::perms::owner_all);
    fs::permissions(bin_ / "squeue", fs::perms::owner_all);
    setenv("PATH", (bin_.string() + ":" + old_path_).c_str(), 1);
  }
  ~FakeSlurm() { setenv("PATH", old_path_.c_str(), 1); }
  std::vector<std::string> calls() const {
    std::vector<std::string> lines;
    std::istringstream in(slurp(bin_.parent_path() / "sbatch.calls"));
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    return lines;
  }

 private:
  fs::path bin_;
  std::string old_path_;
};

TEST(SlurmExecutorOffline, OneArrayPerBatchAndPerJobSettings) {
  const std::string dir = fresh_dir("offline-settings");
  const CleanUp cleanup{dir};
  FakeSlurm fake(dir);
  SlurmOptions o = options_for(dir, "soilcal-test-settings");
  o.background = false;
  o.partition = "debug";
  o.max_parallel = 3;
  o.extra_sbatch_args = {"--qos=normal"};
  // Campaign 8 asks for its own partition, memory and an extra option; campaign 9's are wrong.
  o.settings_for = [](const PointJob& j) {
    if (j.campaign_id == 9) return slurm_job_settings_from_json({{"cpus_per_task", "many"}});
    return j.campaign_id == 8
               ? slurm_job_settings_from_json({{"partition", "big"}, {"mem", "8G"}, {"sbatch_args", {"--exclusive"}}})
               : SlurmJobSettings{};
  };
  SlurmExecutor e(o);
  for (int i = 1; i <= 3; ++i) e.submit(quick_job(i, 100 + i, 7));
  e.submit(quick_job(4, 104, 8));
  e.submit(quick_job(5, 105, 9));
  e.poll();
  const auto calls = fake.calls();
  ASSERT_EQ(calls.size(), 2u);
  const auto failed = e.take_results();
  ASSERT_EQ(failed.size(), 1u);
  EXPECT_EQ(failed[0].run_id, 5);
  EXPECT_EQ(failed[0].error, "slurm settings: slurm.cpus_per_task: must be an integer in [1, 1024]");
  EXPECT_NE(calls[0].find("--array=0-2%3"), std::string::npos) << calls[0];
  EXPECT_NE(calls[0].find("--partition=debug"), std::string::npos) << calls[0];
  EXPECT_NE(calls[0].find("--mem=500M"), std::string::npos) << calls[0];
  EXPECT_NE(calls[0].find("--time=00:10:00"), std::string::npos) << calls[0];
  EXPECT_NE(calls[0].find("--qos=normal"), std::string::npos) << calls[0];
  EXPECT_NE(calls[1].find("--array=0-0%3"), std::string::npos) << calls[1];
  EXPECT_NE(calls[1].find("--partition=big"), std::string::npos) << calls[1];
  EXPECT_NE(calls[1].find("--mem=8G"), std::string::npos) << calls[1];
  EXPECT_NE(calls[1].find("--qos=normal --exclusive"), std::string::npos) << calls[1];
  EXPECT_EQ(e.task_of(2), "4242_1");
  EXPECT_EQ(e.task_of(4), "4242_0");
  const json id = json::parse(slurp(e.path_of(e.key_of(quick_job(3, 103, 7)), ".jobid")));
  EXPECT_EQ(id.at("array_job_id"), "4242");
  EXPECT_EQ(id.at("task"), 2);
  // The spec a task reads is the job as run-point takes it.
  EXPECT_EQ(point_job_from_json(json::parse(slurp(e.path_of("c7-r1-s101", ".json")))).seed, 101u);
  EXPECT_THROW(slurm_job_settings_from_json({{"partiton", "x"}}), std::invalid_argument);
}

TEST(SlurmExecutorOffline, TimeLimitFollowsTheJobsWhenNotSet) {
  const std::string dir = fresh_dir("offline-time");
  const CleanUp cleanup{dir};
  FakeSlurm fake(dir);
  SlurmOptions o = options_for(dir, "soilcal-test-time");
  o.background = false;
  o.time_limit.clear();
  o.mem.clear();
  SlurmExecutor e(o);
  PointJob a = quick_job(1, 1), b = quick_job(2, 2);
  a.time_limit_s = 300;
  b.time_limit_s = 900;  // the longest of the array: 15 min + 1 for start-up
  e.submit(a);
  e.submit(b);
  e.poll();
  const auto calls = fake.calls();
  ASSERT_EQ(calls.size(), 1u);
  EXPECT_NE(calls[0].find("--time=16 "), std::string::npos) << calls[0];
  EXPECT_EQ(calls[0].find("--mem"), std::string::npos) << calls[0];
  EXPECT_EQ(calls[0].find("--partition"), std::string::npos) << calls[0];
}

TEST(SlurmExecutorOffline, JobIdFileOfAVanishedTaskIsSubmittedAgain) {
  // A restart finds the job id of a task that ended without a result while the service was down:
  // squeue no longer knows it, or the id now belongs to another job (a controller whose state was
  // cleared counts from 1 again). That job is submitted again, not waited for.
  const std::string dir = fresh_dir("offline-vanished");
  const CleanUp cleanup{dir};
  FakeSlurm fake(dir, "echo '4242;cluster'", "echo '17_0|RUNNING|someone-elses-job'");
  SlurmOptions o = options_for(dir, "soilcal-test-vanished");
  o.background = false;
  SlurmExecutor e(o);
  const PointJob job = quick_job(3, 33);
  const std::string key = e.key_of(job);
  std::ofstream(e.path_of(key, ".json")) << to_json(job).dump(2) << "\n";
  std::ofstream(e.path_of(key, ".jobid"))
      << json{{"array_job_id", "17"}, {"task", 0}, {"task_id", "17_0"}, {"resubmits", 0}}.dump();
  e.submit(job);
  e.poll();
  ASSERT_EQ(fake.calls().size(), 1u);
  EXPECT_EQ(e.reattached(), 0);
  EXPECT_EQ(e.task_of(3), "4242_0");
  EXPECT_EQ(json::parse(slurp(e.path_of(key, ".jobid"))).at("array_job_id"), "4242");
}

TEST(SlurmExecutorOffline, ClusterThatRefusesSbatchFailsTheJobsAfterThreeTries) {
  const std::string dir = fresh_dir("offline-refused");
  const CleanUp cleanup{dir};
  FakeSlurm fake(dir, "echo 'sbatch: error: invalid partition specified: nope' >&2; exit 1");
  SlurmOptions o = options_for(dir, "soilcal-test-refused");
  o.background = false;
  o.poll_interval_s = 0.1;
  SlurmExecutor e(o);
  e.submit(quick_job(1, 1));
  const auto results = wait_results(e, 1, 10);
  ASSERT_EQ(results.size(), 1u);
  EXPECT_FALSE(results[0].ok);
  EXPECT_EQ(results[0].error, "sbatch failed: sbatch: error: invalid partition specified: nope");
  EXPECT_EQ(fake.calls().size(), 3u);
  EXPECT_NE(e.last_error().find("invalid partition"), std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// Against the daemons

TEST(SlurmExecutorCluster, ArrayOfThreeGivesTheInProcessResultsBitForBit) {
  REQUIRE_CLUSTER();
  const std::string dir = fresh_dir("same");
  const CleanUp cleanup{dir};
  const auto t0 = Clock::now();
  SlurmExecutor slurm(options_for(dir, "soilcal-test-same"));
  const std::vector<PointJob> jobs = {quick_job(1, 11), quick_job(2, 12), quick_job(3, 13)};
  for (const auto& j : jobs) slurm.submit(j);
  EXPECT_EQ(slurm.in_flight(), 3);
  slurm.take_progress();  // the next poll: one array of three

  // The same jobs in process, meanwhile (one worker: the cluster has the other core).
  ThreadPoolExecutor local(1);
  for (const auto& j : jobs) local.submit(j);
  auto in_process = wait_results(local, 3, 240);
  auto on_slurm = wait_results(slurm, 3, 240);
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  ASSERT_EQ(on_slurm.size(), 3u);
  ASSERT_EQ(in_process.size(), 3u);
  EXPECT_EQ(slurm.sbatch_calls(), 1) << "the three jobs are one array";
  EXPECT_EQ(slurm.in_flight(), 0);
  std::map<std::int64_t, PointResult> by_run;
  for (auto& r : in_process) by_run[r.run_id] = r;
  for (const auto& r : on_slurm) {
    SCOPED_TRACE("run " + std::to_string(r.run_id));
    // The executor's job is to give the same answer; whether a seed's simulation succeeds is
    // the rig's business (both ways), but a Slurm-level failure would show here.
    EXPECT_EQ(r.error.find("slurm"), std::string::npos) << r.error;
    const PointResult& local_r = by_run.at(r.run_id);
    EXPECT_EQ(r.ok, local_r.ok);
    EXPECT_EQ(r.error, local_r.error);
    std::uint64_t a = 0, b = 0;
    std::memcpy(&a, &r.response, sizeof a);
    std::memcpy(&b, &local_r.response, sizeof b);
    EXPECT_EQ(a, b) << "slurm " << r.response << " vs in process " << local_r.response;
    EXPECT_EQ(comparable(r.result), comparable(local_r.result));
  }
  // Files: spec, result and jobid per key; one array script.
  for (const auto& j : jobs) {
    const std::string key = slurm.key_of(j);
    EXPECT_TRUE(fs::exists(slurm.path_of(key, ".json")));
    EXPECT_TRUE(fs::exists(slurm.path_of(key, ".result.json")));
    const json id = json::parse(slurp(slurm.path_of(key, ".jobid")));
    EXPECT_EQ(id.at("task").get<int>(), j.run_id - 1);
  }
  std::cout << "[ timing ] 3 quick AoR points on Slurm (%2) with 3 in process alongside: " << wall << " s\n";
}

TEST(SlurmExecutorCluster, ScancelledTaskIsResubmittedAndItsResultArrives) {
  REQUIRE_CLUSTER();
  const std::string dir = fresh_dir("scancel");
  const CleanUp cleanup{dir};
  const auto t0 = Clock::now();
  SlurmExecutor slurm(options_for(dir, "soilcal-test-scancel"));
  slurm.submit(quick_job(1, 21));
  slurm.take_progress();
  // Wait until the task runs, then kill it from outside, as a node failure or an admin would.
  std::string task;
  const auto end = Clock::now() + std::chrono::seconds(60);
  while (Clock::now() < end) {
    slurm.take_progress();
    if (const auto t = slurm.task_of(1); t && squeue_state(*t) == "RUNNING") {
      task = *t;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  ASSERT_FALSE(task.empty()) << "the task never ran";
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const CommandOutput c = run_command({"scancel", task});
  ASSERT_EQ(c.status, 0) << c.err;
  const auto results = wait_results(slurm, 1, 180);
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  ASSERT_EQ(results.size(), 1u);
  EXPECT_TRUE(results[0].ok) << results[0].error;
  EXPECT_EQ(slurm.resubmitted(), 1);
  EXPECT_EQ(slurm.sbatch_calls(), 2) << "the first array and the resubmission";
  const json id = json::parse(slurp(slurm.path_of(slurm.key_of(quick_job(1, 21)), ".jobid")));
  EXPECT_NE(id.at("task_id").get<std::string>(), task) << "the result came from a new task";
  EXPECT_EQ(id.at("resubmits").get<int>(), 1);
  std::cout << "[ timing ] scancel of " << task << " and its resubmission: " << wall << " s\n";
}

TEST(SlurmExecutorCluster, LostTaskFailsAfterItsResubmitsWithTheSlurmState) {
  REQUIRE_CLUSTER();
  // A binary that exits without writing a result, like a task killed on its node.
  const std::string dir = fresh_dir("lost");
  const CleanUp cleanup{dir};
  const fs::path fake = fs::path(dir) / "fake-soilcal";
  std::ofstream(fake) << "#!/bin/sh\necho 'fake soilcal: exits without a result' >&2\nexit 1\n";
  fs::permissions(fake, fs::perms::owner_all);
  SlurmOptions o = options_for(dir, "soilcal-test-lost");
  o.binary = fake.string();
  o.max_resubmits = 1;
  SlurmExecutor slurm(o);
  slurm.submit(quick_job(1, 1));
  const auto results = wait_results(slurm, 1, 90);
  ASSERT_EQ(results.size(), 1u);
  EXPECT_FALSE(results[0].ok);
  EXPECT_NE(results[0].error.find("ended without a result (state FAILED)"), std::string::npos) << results[0].error;
  EXPECT_NE(results[0].error.find("fake soilcal: exits without a result"), std::string::npos) << results[0].error;
  EXPECT_EQ(slurm.sbatch_calls(), 2);
}

TEST(SlurmExecutorCluster, CancelScancelsTheArrayTask) {
  REQUIRE_CLUSTER();
  const std::string dir = fresh_dir("cancel");
  const CleanUp cleanup{dir};
  SlurmExecutor slurm(options_for(dir, "soilcal-test-cancel"));
  slurm.submit(quick_job(1, 41));
  slurm.take_progress();
  std::optional<std::string> task;
  const auto end = Clock::now() + std::chrono::seconds(30);
  while (!task && Clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    task = slurm.task_of(1);
  }
  ASSERT_TRUE(task);
  slurm.cancel(1);
  const auto results = wait_results(slurm, 1, 30);
  ASSERT_EQ(results.size(), 1u);
  EXPECT_FALSE(results[0].ok);
  EXPECT_EQ(results[0].error, "cancelled");
  // Gone from the queue (or shown as cancelled while the controller keeps it).
  const auto gone_by = Clock::now() + std::chrono::seconds(20);
  std::string state = squeue_state(*task);
  while (!state.empty() && state != "CANCELLED" && Clock::now() < gone_by) {
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    state = squeue_state(*task);
  }
  EXPECT_TRUE(state.empty() || state == "CANCELLED") << *task << " is still " << state;
  EXPECT_EQ(slurm.resubmitted(), 0);
}

TEST(SlurmExecutorCluster, SecondExecutorReattachesInsteadOfSubmittingAgain) {
  REQUIRE_CLUSTER();
  const std::string dir = fresh_dir("reattach");
  const CleanUp cleanup{dir};
  const std::string name = "soilcal-test-reattach";
  const auto t0 = Clock::now();
  // Seeds whose quick simulation succeeds (the bit-for-bit test runs them too).
  const std::vector<PointJob> jobs = {quick_job(1, 11, 8), quick_job(2, 12, 8)};
  std::map<std::string, std::string> jobid_files;
  {
    SlurmExecutor first(options_for(dir, name));
    for (const auto& j : jobs) first.submit(j);
    first.take_progress();
    const auto end = Clock::now() + std::chrono::seconds(30);
    while (Clock::now() < end && !(first.task_of(1) && first.task_of(2)))
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ASSERT_TRUE(first.task_of(1) && first.task_of(2));
    EXPECT_EQ(first.sbatch_calls(), 1);
    for (const auto& j : jobs) jobid_files[first.key_of(j)] = slurp(first.path_of(first.key_of(j), ".jobid"));
  }  // the service stops; its jobs go on
  ASSERT_EQ(arrays_named(name).size(), 1u);
  // Still queued or running when the second service comes up: it re-attaches through squeue.
  int alive = 0;
  for (const auto& [key, text] : jobid_files)
    if (!squeue_state(json::parse(text).at("task_id").get<std::string>()).empty()) ++alive;
  EXPECT_GE(alive, 1);

  SlurmExecutor second(options_for(dir, name));
  for (const auto& j : jobs) second.submit(j);
  const auto results = wait_results(second, 2, 180);
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  ASSERT_EQ(results.size(), 2u);
  for (const auto& r : results) EXPECT_TRUE(r.ok) << r.error;
  EXPECT_EQ(results[0].run_id + results[1].run_id, 3);
  EXPECT_EQ(second.sbatch_calls(), 0) << "re-attached, not submitted again";
  EXPECT_EQ(second.reattached(), 2);
  EXPECT_LE(arrays_named(name).size(), 1u) << "one array job in squeue";
  for (const auto& [key, text] : jobid_files) EXPECT_EQ(slurp(second.path_of(key, ".jobid")), text) << key;
  std::cout << "[ timing ] re-attach to 2 running points: " << wall << " s\n";
}

}  // namespace
}  // namespace soilcal::service
