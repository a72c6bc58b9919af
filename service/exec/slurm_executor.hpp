#pragma once
/// Runs campaign points as Slurm job arrays (docs/SLURM.md).
///
/// submit() buffers jobs; the next poll writes each job's spec to the shared work directory and
/// submits the whole buffer as ONE `sbatch --array=0-(n-1)%K`, whose task i runs
/// `soilcal run-point --spec DIR/<key>.json --out DIR/<key>.result.json` for the i-th key.
/// Tasks are followed with squeue (and sacct when accounting answers); the result files are the
/// ground truth. A task that ends without a result file (node failure, time limit, scancel) is
/// resubmitted up to max_resubmits times and then reported as a failed PointResult. This class
/// writes files in work_dir only: the service that owns it stays the only writer of SQLite.
///
/// Keys are c<campaign>-r<run>-s<seed> (a retried run comes back with a new seed, so a new key).
/// Each submitted key has DIR/<key>.jobid ({"array_job_id", "task", "resubmits"}): a restarted
/// service that submits the same job again re-attaches to the task still queued or running, or
/// takes its result file, instead of submitting it again. The destructor stops polling and
/// leaves the jobs running.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "service/exec/executor.hpp"
#include "service/exec/subprocess.hpp"  // run_command: the Slurm clients

namespace soilcal::service {

/// One job's sbatch settings where they differ from the service's (a campaign's own partition,
/// time limit, memory...): empty strings and 0 keep the SlurmOptions value; sbatch_args are
/// added after SlurmOptions::extra_sbatch_args. Jobs with different settings go in different arrays.
struct SlurmJobSettings {
  std::string partition, time_limit, mem;
  int cpus_per_task = 0;
  std::vector<std::string> extra_sbatch_args;
  bool operator==(const SlurmJobSettings&) const = default;
};
/// From {"partition", "time_limit", "cpus_per_task", "mem", "sbatch_args": ["--qos=x"]} (all
/// optional; null is no override). Throws std::invalid_argument naming the field.
SlurmJobSettings slurm_job_settings_from_json(const nlohmann::json& j);
nlohmann::json to_json(const SlurmJobSettings& s);

struct SlurmOptions {
  std::string work_dir;                        ///< on a filesystem shared with the compute nodes
  std::string binary;                          ///< the soilcal binary, as the nodes see it
  std::string partition;                       ///< sbatch --partition; empty: the cluster's default
  std::string time_limit;                      ///< sbatch --time ("00:30:00"); empty: the jobs' time_limit_s + 1 min
  int cpus_per_task = 1;                       ///< sbatch --cpus-per-task
  std::string mem = "1G";                      ///< sbatch --mem; empty: the partition's default
  int max_parallel = 0;                        ///< array throttle %K; 0: no throttle
  int max_batch = 1000;                        ///< most tasks in one array (larger buffers are split)
  int max_in_flight = 1000;                    ///< free_slots() = max_in_flight - in_flight()
  std::vector<std::string> extra_sbatch_args;  ///< passed to sbatch as they are (e.g. "--qos=long")
  int max_resubmits = 2;                       ///< per key, for tasks that ended without a result
  double poll_interval_s = 5;                  ///< squeue at most this often
  double batch_settle_s = 0.3;                 ///< the buffer goes out when nothing was added for this long
  double lost_grace_s = 3;                     ///< a task gone from squeue gets this long for its file to show
  std::string job_name = "soilcal";            ///< sbatch --job-name
  double command_timeout_s = 60;               ///< a Slurm client that takes longer is killed (poll retried)
  bool background = true;                      ///< poll in a thread; false: only poll() and take_*() poll
  /// Per-job settings (e.g. from the job's campaign spec); empty: every job uses the above.
  /// Called from the polling thread without the executor's lock.
  std::function<SlurmJobSettings(const PointJob&)> settings_for;
};

class SlurmExecutor final : public Executor {
 public:
  /// Creates work_dir. Throws std::invalid_argument on bad options (no work_dir, no binary,
  /// non-positive counts).
  explicit SlurmExecutor(SlurmOptions options);
  ~SlurmExecutor() override;
  SlurmExecutor(const SlurmExecutor&) = delete;
  SlurmExecutor& operator=(const SlurmExecutor&) = delete;

  int free_slots() const override;
  void submit(PointJob job) override;
  std::vector<PointResult> take_results() override;
  std::vector<ProgressUpdate> take_progress() override;
  void cancel(std::int64_t run_id) override;
  int in_flight() const override;

  /// One poll now: submit the whole buffer, scancel, squeue, read result files. Thread-safe;
  /// never throws (see last_error()). The background thread (or take_*() without it) polls by
  /// itself: the buffer once it settled, squeue every poll_interval_s.
  void poll();
  /// What went wrong in the last poll that failed (empty if none did).
  std::string last_error() const;
  const SlurmOptions& options() const { return options_; }
  /// Arrays submitted with sbatch by this executor (re-attached tasks do not count).
  int sbatch_calls() const { return sbatch_calls_.load(); }
  /// Tasks this executor re-attached to instead of submitting them.
  int reattached() const { return reattached_.load(); }
  /// Tasks resubmitted after they ended without a result.
  int resubmitted() const { return resubmitted_.load(); }
  /// Where a job's files go: DIR/<key>.json, .result.json, .jobid.
  std::string key_of(const PointJob& job) const;
  std::string path_of(const std::string& key, const std::string& suffix) const;
  /// The array task running a run now ("123_4"), if submitted.
  std::optional<std::string> task_of(std::int64_t run_id) const;

 private:
  enum class Phase { buffered, submitted };
  struct Task {
    PointJob job;
    std::string key;
    Phase phase = Phase::buffered;
    std::string array_id;  ///< "123"
    int index = -1;        ///< the array task index
    int resubmits = 0;
    int submit_failures = 0;  ///< sbatch refusals in a row
    bool fresh = true;        ///< buffered and not yet looked at by a poll
    std::chrono::steady_clock::time_point buffered_at{};
    bool done = false;  ///< its result is in results_
    bool cancel_requested = false, scancel_sent = false;
    std::string state;  ///< last squeue state
    std::optional<std::chrono::steady_clock::time_point> missing_since;
  };

  void loop();
  bool due() const;
  void poll_once(bool flush_all);
  bool batch_ready() const;
  /// A buffered job on its way to sbatch.
  struct Pending {
    std::int64_t run_id;
    std::string key, spec;  ///< spec: the job's JSON as written to DIR/<key>.json
    int resubmits;
    double time_limit_s;
    SlurmJobSettings settings;
    PointJob job;
  };
  /// A job a previous service already submitted: its task, to follow instead of submitting again.
  struct Attach {
    std::int64_t run_id;
    std::string array_id;
    int index, resubmits;
  };
  void flush_buffer(bool all);
  std::vector<Pending> collect_buffered(bool all);
  std::vector<Pending> apply_job_settings(std::vector<Pending> pending);
  /// Attaches the jobs already submitted; returns the ones to submit.
  std::vector<Pending> reattach(std::vector<Pending> pending);
  void check_in_squeue(std::map<std::string, std::vector<std::pair<Pending, nlohmann::json>>>& by_array,
                       std::vector<Attach>& attach, std::vector<Pending>& to_submit);
  void attach_tasks(const std::vector<Attach>& attach);
  std::vector<std::vector<const Pending*>> group_by_settings(const std::vector<Pending>& to_submit) const;
  std::string write_array_script(const std::vector<std::string>& keys) const;
  std::vector<std::string> sbatch_argv(const SlurmJobSettings& settings, std::size_t tasks, double longest_s,
                                       const std::string& script) const;
  void submit_array(const std::vector<const Pending*>& group);
  void send_cancels();
  void follow();
  bool take_result_file(Task& t);
  void take_result_text(Task& t, const std::string& text);
  void finish(Task& t, PointResult r);
  void lost(Task& t, const std::string& state);
  std::map<std::string, std::string> squeue_states(const std::set<std::string>& array_ids, bool& ok);
  std::map<std::string, std::string> sacct_states(const std::set<std::string>& task_ids);
  void write_jobid(const Task& t) const;

  const SlurmOptions options_;
  mutable std::mutex mutex_;  ///< tasks_, results_, progress_
  std::mutex poll_mutex_;     ///< one poll at a time
  std::condition_variable wake_;
  std::map<std::int64_t, Task> tasks_;  ///< by run id: submitted and not yet taken back
  std::vector<PointResult> results_;
  std::map<std::int64_t, ProgressUpdate> progress_;
  std::chrono::steady_clock::time_point last_follow_{};
  bool flush_requested_ = false;
  bool stopping_ = false;
  std::string last_error_;
  std::optional<bool> accounting_;  ///< unknown until sacct is tried
  std::atomic<int> sbatch_calls_{0}, reattached_{0}, resubmitted_{0};
  std::thread thread_;
};

}  // namespace soilcal::service
