#include "service/exec/slurm_executor.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/range_error.hpp"

namespace soilcal::service {
using nlohmann::json;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::string last_line(const std::string& text) {
  const std::string t = trim(text);
  const auto nl = t.find_last_of('\n');
  return nl == std::string::npos ? t : t.substr(nl + 1);
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += "'\\''";
    else q += c;
  }
  return q + "'";
}

std::optional<std::string> read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_atomically(const fs::path& p, const std::string& text) {
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write '" + tmp.string() + "'");
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write '" + tmp.string() + "'");
  }
  fs::rename(tmp, p);
}

/// The .jobid file of a key whose spec on disk is the one to submit; null if none or unreadable.
json read_jobid_file(const fs::path& path) {
  const auto text = read_text(path);
  if (!text) return nullptr;
  try {
    return json::parse(*text);
  } catch (const json::exception&) {
    return nullptr;
  }
}

/// States after which a task runs no more (squeue -t all keeps them for MinJobAge seconds).
bool is_terminal(const std::string& state) {
  static const std::set<std::string> ended = {"BOOT_FAIL", "CANCELLED",     "COMPLETED", "DEADLINE", "FAILED",
                                              "NODE_FAIL", "OUT_OF_MEMORY", "PREEMPTED", "TIMEOUT",  "REVOKED"};
  return ended.count(state) > 0;
}

/// sbatch --time from seconds: minutes, rounded up, with a minute for start-up and writing.
std::string minutes_for(double seconds) {
  const long minutes = std::max(1L, static_cast<long>(std::ceil(seconds / 60.0)) + 1);
  return std::to_string(minutes);
}

std::string task_id(const std::string& array_id, int index) { return array_id + "_" + std::to_string(index); }

}  // namespace

// ---------------------------------------------------------------------------------------------
// Per-job settings

SlurmJobSettings slurm_job_settings_from_json(const json& j) {
  SlurmJobSettings s;
  if (j.is_null()) return s;
  if (!j.is_object()) throw std::invalid_argument("slurm: settings must be an object");
  for (const auto& [name, value] : j.items()) {
    const auto text = [&](std::string& field) {
      if (!value.is_string()) throw std::invalid_argument("slurm." + name + ": must be a string");
      field = value.get<std::string>();
    };
    if (name == "partition") text(s.partition);
    else if (name == "time_limit") text(s.time_limit);
    else if (name == "mem") text(s.mem);
    else if (name == "cpus_per_task") {
      if (!value.is_number_integer() || value.get<long>() < 1 || value.get<long>() > 1024)
        throw std::invalid_argument("slurm.cpus_per_task: must be an integer in " +
                                    core::interval_text({'[', 1, 1024, ']'}));
      s.cpus_per_task = value.get<int>();
    } else if (name == "sbatch_args") {
      if (!value.is_array()) throw std::invalid_argument("slurm.sbatch_args: must be a list of strings");
      for (const auto& a : value) {
        if (!a.is_string() || a.get<std::string>().rfind("--", 0) != 0)
          throw std::invalid_argument("slurm.sbatch_args: each must be a string starting with --");
        s.extra_sbatch_args.push_back(a.get<std::string>());
      }
    } else {
      throw std::invalid_argument("slurm." + name +
                                  ": unknown (allowed: partition, time_limit, cpus_per_task, mem, sbatch_args)");
    }
  }
  return s;
}

json to_json(const SlurmJobSettings& s) {
  json j = json::object();
  if (!s.partition.empty()) j["partition"] = s.partition;
  if (!s.time_limit.empty()) j["time_limit"] = s.time_limit;
  if (!s.mem.empty()) j["mem"] = s.mem;
  if (s.cpus_per_task > 0) j["cpus_per_task"] = s.cpus_per_task;
  if (!s.extra_sbatch_args.empty()) j["sbatch_args"] = s.extra_sbatch_args;
  return j;
}

// ---------------------------------------------------------------------------------------------
// SlurmExecutor

SlurmExecutor::SlurmExecutor(SlurmOptions options)
    : options_([&] {
        if (options.work_dir.empty())
          throw std::invalid_argument("slurm: work_dir is required (a directory on the shared filesystem)");
        if (options.binary.empty())
          throw std::invalid_argument("slurm: binary is required (the soilcal binary as the nodes see it)");
        if (!fs::exists(options.binary))
          throw std::invalid_argument("slurm: binary '" + options.binary + "' does not exist");
        if (options.cpus_per_task < 1) throw std::invalid_argument("slurm: cpus_per_task must be at least 1");
        if (options.max_parallel < 0)
          throw std::invalid_argument("slurm: max_parallel must be 0 (no throttle) or more");
        if (options.max_batch < 1) throw std::invalid_argument("slurm: max_batch must be at least 1");
        if (options.max_in_flight < 1) throw std::invalid_argument("slurm: max_in_flight must be at least 1");
        if (options.max_resubmits < 0) throw std::invalid_argument("slurm: max_resubmits must be 0 or more");
        if (!(options.poll_interval_s > 0)) throw std::invalid_argument("slurm: poll_interval_s must be positive");
        if (!(options.batch_settle_s >= 0)) throw std::invalid_argument("slurm: batch_settle_s must be 0 or more");
        options.work_dir = fs::absolute(options.work_dir).lexically_normal().string();
        options.binary = fs::absolute(options.binary).lexically_normal().string();
        return options;
      }()) {
  fs::create_directories(fs::path(options_.work_dir) / "logs");
  fs::create_directories(fs::path(options_.work_dir) / "arrays");
  if (options_.background) thread_ = std::thread([this] { loop(); });
}

SlurmExecutor::~SlurmExecutor() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  // Jobs are left to run: a service that starts again re-attaches to them.
}

std::string SlurmExecutor::key_of(const PointJob& job) const {
  return "c" + std::to_string(job.campaign_id) + "-r" + std::to_string(job.run_id) + "-s" + std::to_string(job.seed);
}

std::string SlurmExecutor::path_of(const std::string& key, const std::string& suffix) const {
  return (fs::path(options_.work_dir) / (key + suffix)).string();
}

std::optional<std::string> SlurmExecutor::task_of(std::int64_t run_id) const {
  std::lock_guard lock(mutex_);
  const auto it = tasks_.find(run_id);
  if (it == tasks_.end() || it->second.phase != Phase::submitted || it->second.array_id.empty()) return std::nullopt;
  return task_id(it->second.array_id, it->second.index);
}

int SlurmExecutor::free_slots() const {
  std::lock_guard lock(mutex_);
  return std::max(0, options_.max_in_flight - static_cast<int>(tasks_.size()));
}

int SlurmExecutor::in_flight() const {
  std::lock_guard lock(mutex_);
  return static_cast<int>(tasks_.size());
}

void SlurmExecutor::submit(PointJob job) {
  {
    std::lock_guard lock(mutex_);
    Task t;
    t.key = key_of(job);
    t.buffered_at = Clock::now();
    t.job = std::move(job);
    tasks_[t.job.run_id] = std::move(t);
  }
  // Not flushed here: the orchestrator submits a batch in a loop, and the next poll turns the
  // whole buffer into one array.
}

void SlurmExecutor::cancel(std::int64_t run_id) {
  {
    std::lock_guard lock(mutex_);
    const auto it = tasks_.find(run_id);
    if (it == tasks_.end() || it->second.cancel_requested) return;
    it->second.cancel_requested = true;
    flush_requested_ = true;
  }
  wake_.notify_all();
}

std::vector<PointResult> SlurmExecutor::take_results() {
  if (options_.background) wake_.notify_all();
  else if (due()) poll_once(false);
  std::lock_guard lock(mutex_);
  std::vector<PointResult> out;
  out.swap(results_);
  for (const auto& r : out)
    if (const auto it = tasks_.find(r.run_id); it != tasks_.end() && it->second.done) tasks_.erase(it);
  return out;
}

std::vector<ProgressUpdate> SlurmExecutor::take_progress() {
  if (options_.background) wake_.notify_all();
  else if (due()) poll_once(false);
  std::lock_guard lock(mutex_);
  std::vector<ProgressUpdate> out;
  for (auto& [id, p] : progress_) out.push_back(p);
  progress_.clear();
  return out;
}

bool SlurmExecutor::batch_ready() const {
  // Called with mutex_ held. The orchestrator submits a batch in a loop: the buffer goes out
  // once nothing was added to it for batch_settle_s (or it holds max_batch jobs).
  int fresh = 0;
  Clock::time_point newest{};
  for (const auto& [id, t] : tasks_)
    if (t.phase == Phase::buffered && t.fresh && !t.cancel_requested) {
      ++fresh;
      newest = std::max(newest, t.buffered_at);
    }
  if (fresh == 0) return false;
  return fresh >= options_.max_batch || Clock::now() - newest >= std::chrono::duration<double>(options_.batch_settle_s);
}

bool SlurmExecutor::due() const {
  std::lock_guard lock(mutex_);
  if (flush_requested_ || batch_ready()) return true;
  for (const auto& [id, t] : tasks_)
    if (t.cancel_requested && !t.scancel_sent) return true;
  const bool waiting = std::any_of(tasks_.begin(), tasks_.end(), [](const auto& kv) { return !kv.second.done; });
  return waiting && Clock::now() - last_follow_ >= std::chrono::duration<double>(options_.poll_interval_s);
}

void SlurmExecutor::loop() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    wake_.wait_for(lock,
                   std::chrono::duration<double>(
                       std::max(0.02, std::min({options_.poll_interval_s, options_.batch_settle_s, 0.25}))),
                   [&] { return stopping_ || flush_requested_; });
    if (stopping_) break;
    lock.unlock();
    const bool run = due();
    if (run) poll_once(false);
    lock.lock();
  }
}

void SlurmExecutor::poll() { poll_once(true); }

void SlurmExecutor::poll_once(bool flush_all) {
  std::lock_guard poll_lock(poll_mutex_);
  {
    std::lock_guard lock(mutex_);
    flush_requested_ = false;
  }
  // Cancelled before they were submitted: no Slurm job to stop.
  {
    std::lock_guard lock(mutex_);
    for (auto& [id, t] : tasks_) {
      if (t.phase == Phase::buffered && t.cancel_requested && !t.scancel_sent) {
        t.scancel_sent = true;
        PointResult r;
        r.run_id = id;
        r.error = "cancelled";
        finish(t, std::move(r));
      }
    }
  }
  // Never throws: a poll that failed (a full disk, a work dir gone, a client that cannot start)
  // is tried again at the next one.
  try {
    flush_buffer(flush_all);
    send_cancels();
    follow();
  } catch (const std::exception& e) {
    std::lock_guard lock(mutex_);
    last_error_ = e.what();
  }
}

std::string SlurmExecutor::last_error() const {
  std::lock_guard lock(mutex_);
  return last_error_;
}

void SlurmExecutor::finish(Task& t, PointResult r) {
  // Called with mutex_ held.
  r.run_id = t.job.run_id;
  t.phase = Phase::submitted;
  t.done = true;
  t.missing_since.reset();
  t.cancel_requested = true;  // nothing more to do for it
  t.scancel_sent = true;
  progress_.erase(t.job.run_id);
  results_.push_back(std::move(r));
}

void SlurmExecutor::write_jobid(const Task& t) const {
  const json j{{"array_job_id", t.array_id}, {"task", t.index},        {"task_id", task_id(t.array_id, t.index)},
               {"resubmits", t.resubmits},   {"run_id", t.job.run_id}, {"seed", t.job.seed}};
  write_atomically(path_of(t.key, ".jobid"), j.dump() + "\n");
}

// flush_buffer's phases: collect the buffered jobs, ask for their settings, re-attach the ones a
// previous service already submitted, group the rest by settings, and submit each group as one
// array (its script, then sbatch).

void SlurmExecutor::flush_buffer(bool all) {
  std::vector<Pending> pending = collect_buffered(all);
  if (pending.empty()) return;
  if (options_.settings_for) {
    pending = apply_job_settings(std::move(pending));
    if (pending.empty()) return;
  }
  const std::vector<Pending> to_submit = reattach(std::move(pending));
  for (const auto& group : group_by_settings(to_submit)) submit_array(group);
}

std::vector<SlurmExecutor::Pending> SlurmExecutor::collect_buffered(bool all) {
  std::vector<Pending> pending;
  std::lock_guard lock(mutex_);
  const bool take_fresh = all || batch_ready();  // jobs tried before (sbatch refused) always go
  for (auto& [id, t] : tasks_)
    if (t.phase == Phase::buffered && !t.cancel_requested && (take_fresh || !t.fresh)) {
      t.fresh = false;
      pending.push_back({id, t.key, to_json(t.job).dump(2) + "\n", t.resubmits, t.job.time_limit_s, {}, t.job});
    }
  return pending;
}

std::vector<SlurmExecutor::Pending> SlurmExecutor::apply_job_settings(std::vector<Pending> pending) {
  // The caller's hook, outside our lock.
  std::vector<Pending> usable;
  for (auto& p : pending) {
    try {
      p.settings = options_.settings_for(p.job);
      usable.push_back(std::move(p));
    } catch (const std::exception& e) {
      // Bad settings fail their job only, with the reason; the rest of the batch goes on.
      std::lock_guard lock(mutex_);
      if (const auto it = tasks_.find(p.run_id); it != tasks_.end() && !it->second.done) {
        PointResult r;
        r.error = std::string("slurm settings: ") + e.what();
        finish(it->second, std::move(r));
      }
    }
  }
  return usable;
}

std::vector<SlurmExecutor::Pending> SlurmExecutor::reattach(std::vector<Pending> pending) {
  // Re-attach: the same spec already on disk with a result, or with a task still in squeue.
  std::vector<Pending> to_submit;
  std::vector<Attach> attach;
  std::map<std::string, std::vector<std::pair<Pending, json>>> by_array;  // candidates to check in squeue
  for (auto& p : pending) {
    const fs::path spec = path_of(p.key, ".json"), result = path_of(p.key, ".result.json"),
                   jobid = path_of(p.key, ".jobid");
    const auto on_disk = read_text(spec);
    const bool same_spec = on_disk && *on_disk == p.spec;
    const json id_file = same_spec ? read_jobid_file(jobid) : json();
    const bool resubmission = p.resubmits > 0;  // our own retry of a lost task: never re-attach
    if (same_spec && !resubmission && fs::exists(result)) {
      attach.push_back({p.run_id, id_file.is_object() ? id_file.value("array_job_id", std::string()) : std::string(),
                        id_file.is_object() ? id_file.value("task", -1) : -1,
                        id_file.is_object() ? id_file.value("resubmits", 0) : 0});
      continue;
    }
    if (same_spec && !resubmission && id_file.is_object() && !id_file.value("array_job_id", std::string()).empty()) {
      by_array[id_file.value("array_job_id", std::string())].push_back({p, id_file});
      continue;
    }
    // A new job (or a different one under a key used before, e.g. a fresh database): start clean.
    std::error_code ec;
    fs::remove(result, ec);
    fs::remove(jobid, ec);
    write_atomically(spec, p.spec);
    to_submit.push_back(p);
  }
  if (!by_array.empty()) check_in_squeue(by_array, attach, to_submit);
  if (!attach.empty()) attach_tasks(attach);
  return to_submit;
}

void SlurmExecutor::check_in_squeue(std::map<std::string, std::vector<std::pair<Pending, json>>>& by_array,
                                    std::vector<Attach>& attach, std::vector<Pending>& to_submit) {
  std::set<std::string> ids;
  for (const auto& [a, v] : by_array) ids.insert(a);
  bool ok = false;
  const auto states = squeue_states(ids, ok);
  for (auto& [array_id, cands] : by_array) {
    for (auto& [p, id_file] : cands) {
      const int index = id_file.value("task", -1);
      const auto it = states.find(task_id(array_id, index));
      if (ok && it != states.end() && !is_terminal(it->second)) {
        attach.push_back({p.run_id, array_id, index, id_file.value("resubmits", 0)});
      } else if (!ok) {
        // Cannot tell now: leave it buffered for the next poll rather than submit it twice.
      } else if (fs::exists(path_of(p.key, ".result.json"))) {
        attach.push_back({p.run_id, array_id, index, id_file.value("resubmits", 0)});  // it just finished
      } else {
        to_submit.push_back(p);
      }
    }
  }
}

void SlurmExecutor::attach_tasks(const std::vector<Attach>& attach) {
  std::lock_guard lock(mutex_);
  for (const auto& a : attach) {
    const auto it = tasks_.find(a.run_id);
    if (it == tasks_.end() || it->second.phase != Phase::buffered) continue;
    Task& t = it->second;
    t.phase = Phase::submitted;
    t.array_id = a.array_id;
    t.index = a.index;
    t.resubmits = a.resubmits;
    t.state = "ATTACHED";
    reattached_++;
  }
}

std::vector<std::vector<const SlurmExecutor::Pending*>> SlurmExecutor::group_by_settings(
    const std::vector<Pending>& to_submit) const {
  // Jobs with the same sbatch settings go in one array (of at most max_batch tasks).
  std::vector<std::vector<const Pending*>> groups;
  for (const auto& p : to_submit) {
    auto g = std::find_if(groups.begin(), groups.end(), [&](const auto& v) {
      return v.front()->settings == p.settings && v.size() < static_cast<std::size_t>(options_.max_batch);
    });
    if (g == groups.end()) groups.push_back({&p});
    else g->push_back(&p);
  }
  return groups;
}

std::string SlurmExecutor::write_array_script(const std::vector<std::string>& keys) const {
  // One array: task i runs keys[i].
  static std::atomic<int> counter{0};
  const auto stamp =
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count();
  const fs::path script =
      fs::path(options_.work_dir) / "arrays" /
      ("array-" + std::to_string(stamp) + "-" + std::to_string(getpid()) + "-" + std::to_string(counter++) + ".sh");
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# soilcal SlurmExecutor: " << keys.size() << " points; task i runs keys[i] (docs/SLURM.md)\n"
    << "keys=(";
  for (const auto& k : keys) s << ' ' << k;
  s << " )\n"
    << "key=${keys[$SLURM_ARRAY_TASK_ID]}\n"
    << "dir=" << shell_quote(options_.work_dir) << "\n"
    << "echo \"soilcal: task ${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID} runs $key on $(hostname)\" >&2\n"
    << "exec " << shell_quote(options_.binary)
    << " run-point --spec \"$dir/$key.json\" --out \"$dir/$key.result.json\"\n";
  write_atomically(script, s.str());
  fs::permissions(script, fs::perms::owner_all | fs::perms::group_read | fs::perms::others_read);
  return script.string();
}

std::vector<std::string> SlurmExecutor::sbatch_argv(const SlurmJobSettings& job_settings, std::size_t tasks,
                                                    double longest_s, const std::string& script) const {
  std::vector<std::string> argv = {"sbatch", "--parsable"};
  std::string array = "--array=0-" + std::to_string(tasks - 1);
  if (options_.max_parallel > 0) array += "%" + std::to_string(options_.max_parallel);
  argv.push_back(array);
  argv.push_back("--job-name=" + options_.job_name);
  argv.push_back("--output=" + (fs::path(options_.work_dir) / "logs" / "%A_%a.out").string());
  argv.push_back("--chdir=" + options_.work_dir);
  const auto pick = [](const std::string& job, const std::string& service) { return job.empty() ? service : job; };
  const std::string partition = pick(job_settings.partition, options_.partition);
  const std::string time_limit = pick(job_settings.time_limit, options_.time_limit);
  const std::string mem = pick(job_settings.mem, options_.mem);
  const int cpus = job_settings.cpus_per_task > 0 ? job_settings.cpus_per_task : options_.cpus_per_task;
  if (!partition.empty()) argv.push_back("--partition=" + partition);
  argv.push_back("--time=" + (time_limit.empty() ? minutes_for(longest_s) : time_limit));
  argv.push_back("--cpus-per-task=" + std::to_string(cpus));
  if (!mem.empty()) argv.push_back("--mem=" + mem);
  for (const auto& a : options_.extra_sbatch_args) argv.push_back(a);
  for (const auto& a : job_settings.extra_sbatch_args) argv.push_back(a);
  argv.push_back(script);
  return argv;
}

void SlurmExecutor::submit_array(const std::vector<const Pending*>& group) {
  std::vector<std::int64_t> ids;
  std::vector<std::string> keys;
  double longest_s = 0;
  for (const Pending* p : group) {
    ids.push_back(p->run_id);
    keys.push_back(p->key);
    longest_s = std::max(longest_s, p->time_limit_s);
  }
  const std::string script = write_array_script(keys);
  const CommandOutput r =
      run_command(sbatch_argv(group.front()->settings, keys.size(), longest_s, script), options_.command_timeout_s);
  sbatch_calls_++;
  const std::string array_id = trim(r.out.substr(0, r.out.find(';')));
  const bool ok = r.status == 0 && !array_id.empty() &&
                  std::all_of(array_id.begin(), array_id.end(), [](char c) { return c >= '0' && c <= '9'; });
  const std::string why = trim(r.err.empty() ? r.out : r.err);
  std::lock_guard lock(mutex_);
  if (!ok) last_error_ = "sbatch failed (status " + std::to_string(r.status) + "): " + why;
  for (std::size_t j = 0; j < ids.size(); ++j) {
    const auto it = tasks_.find(ids[j]);
    if (it == tasks_.end() || it->second.phase != Phase::buffered || it->second.key != keys[j]) continue;
    Task& t = it->second;
    if (!ok) {
      // Kept buffered and tried at the next poll; a cluster that keeps refusing fails the job.
      if (++t.submit_failures >= 3) {
        PointResult res;
        res.error = "sbatch failed: " + why;
        finish(t, std::move(res));
      }
      continue;
    }
    t.phase = Phase::submitted;
    t.array_id = array_id;
    t.index = static_cast<int>(j);
    t.state = "SUBMITTED";
    t.submit_failures = 0;
    t.missing_since.reset();
    try {
      write_jobid(t);
    } catch (const std::exception&) {
      // Without the file a restart submits the job again; it still runs now.
    }
    progress_[t.job.run_id] = {t.job.run_id, 0.0, "slurm " + task_id(array_id, t.index) + " submitted"};
  }
}

void SlurmExecutor::send_cancels() {
  std::vector<std::pair<std::int64_t, std::string>> to_cancel;
  {
    std::lock_guard lock(mutex_);
    for (const auto& [id, t] : tasks_)
      if (t.phase == Phase::submitted && t.cancel_requested && !t.scancel_sent)
        to_cancel.emplace_back(id, t.array_id.empty() ? std::string() : task_id(t.array_id, t.index));
  }
  if (to_cancel.empty()) return;
  std::vector<std::string> argv = {"scancel"};
  for (const auto& [id, task] : to_cancel)
    if (!task.empty()) argv.push_back(task);
  if (argv.size() > 1) {
    const CommandOutput r = run_command(argv, options_.command_timeout_s);
    // scancel of a task that already ended fails harmlessly; a cluster that does not answer is
    // tried again at the next poll.
    if (r.status != 0 && r.err.find("Invalid job id") == std::string::npos &&
        r.err.find("already completed") == std::string::npos && r.err.find("is being cancelled") == std::string::npos)
      return;
  }
  std::lock_guard lock(mutex_);
  for (const auto& [id, task] : to_cancel) {
    const auto it = tasks_.find(id);
    if (it == tasks_.end() || it->second.scancel_sent) continue;
    Task& t = it->second;
    t.scancel_sent = true;
    if (fs::exists(path_of(t.key, ".result.json"))) continue;  // finished first: follow() takes it
    PointResult res;
    res.error = "cancelled";
    finish(t, std::move(res));
  }
}

std::map<std::string, std::string> SlurmExecutor::squeue_states(const std::set<std::string>& array_ids, bool& ok) {
  std::map<std::string, std::string> states;
  ok = false;
  if (array_ids.empty()) {
    ok = true;
    return states;
  }
  std::string list;
  for (const auto& a : array_ids) list += (list.empty() ? "" : ",") + a;
  // -r: one line per array task, pending ones too; -t all: ended tasks stay for MinJobAge.
  const CommandOutput r =
      run_command({"squeue", "-h", "-r", "-t", "all", "-j", list, "-o", "%i|%T|%j"}, options_.command_timeout_s);
  if (r.status != 0) {
    // Every listed job already purged from the controller: nothing is queued or running.
    if (r.err.find("Invalid job id") != std::string::npos) ok = true;
    return states;
  }
  std::istringstream in(r.out);
  std::string line;
  while (std::getline(in, line)) {
    const auto bar = line.find('|');
    const auto bar2 = bar == std::string::npos ? bar : line.find('|', bar + 1);
    if (bar2 == std::string::npos) continue;
    // A job id in an old .jobid file may belong to someone else's job by now (a controller
    // whose state was cleared counts from 1 again): only jobs of our name are ours.
    if (trim(line.substr(bar2 + 1)) != options_.job_name) continue;
    states[trim(line.substr(0, bar))] = trim(line.substr(bar + 1, bar2 - bar - 1));
  }
  ok = true;
  return states;
}

std::map<std::string, std::string> SlurmExecutor::sacct_states(const std::set<std::string>& task_ids) {
  std::map<std::string, std::string> states;
  if (task_ids.empty() || accounting_ == false) return states;
  std::string list;
  for (const auto& t : task_ids) list += (list.empty() ? "" : ",") + t;
  const CommandOutput r =
      run_command({"sacct", "-n", "-P", "-X", "-j", list, "-o", "JobID,State"}, options_.command_timeout_s);
  if (r.status != 0 || r.err.find("disabled") != std::string::npos || r.out.find("disabled") != std::string::npos) {
    accounting_ = false;  // accounting is off here: the result files are the ground truth
    return states;
  }
  accounting_ = true;
  std::istringstream in(r.out);
  std::string line;
  while (std::getline(in, line)) {
    const auto bar = line.find('|');
    if (bar == std::string::npos) continue;
    std::string state = trim(line.substr(bar + 1));
    state = state.substr(0, state.find(' '));  // "CANCELLED by 0"
    states[trim(line.substr(0, bar))] = state;
  }
  return states;
}

bool SlurmExecutor::take_result_file(Task& t) {
  // Called with mutex_ held.
  const auto text = read_text(path_of(t.key, ".result.json"));
  if (!text) return false;
  take_result_text(t, *text);
  return true;
}

void SlurmExecutor::take_result_text(Task& t, const std::string& text) {
  // Called with mutex_ held.
  PointResult r;
  try {
    r = point_result_from_json(json::parse(text));
  } catch (const std::exception& e) {
    r = PointResult{};
    r.error = "slurm task " + task_id(t.array_id, t.index) + " wrote an unreadable result: " + e.what();
  }
  if (t.cancel_requested && !r.ok && r.error.empty()) r.error = "cancelled";
  finish(t, std::move(r));
}

void SlurmExecutor::lost(Task& t, const std::string& state) {
  // Called with mutex_ held.
  const std::string id = task_id(t.array_id, t.index);
  if (t.resubmits < options_.max_resubmits) {
    t.resubmits++;
    resubmitted_++;
    t.phase = Phase::buffered;
    t.fresh = true;
    t.buffered_at = Clock::now();
    t.missing_since.reset();
    t.state.clear();
    flush_requested_ = true;
    progress_[t.job.run_id] = {t.job.run_id, 0.0,
                               "slurm " + id + " ended without a result (state " + state + "); resubmitting (" +
                                   std::to_string(t.resubmits) + "/" + std::to_string(options_.max_resubmits) + ")"};
    return;
  }
  PointResult r;
  r.error = "slurm task " + id + " ended without a result (state " + state + ")";
  if (t.resubmits > 0) r.error += " after " + std::to_string(t.resubmits) + " resubmits";
  const fs::path log = fs::path(options_.work_dir) / "logs" / (id + ".out");
  if (const auto text = read_text(log); text && !trim(*text).empty())
    r.error += "; " + log.string() + ": " + last_line(*text);
  finish(t, std::move(r));
}

void SlurmExecutor::follow() {
  struct Seen {
    std::int64_t run_id;
    std::string key, tid;
    std::optional<std::string> result;
  };
  std::vector<Seen> seen;
  std::set<std::string> arrays;
  {
    std::lock_guard lock(mutex_);
    last_follow_ = Clock::now();
    for (const auto& [id, t] : tasks_) {
      if (t.phase != Phase::submitted || t.done) continue;
      seen.push_back({id, t.key, t.array_id.empty() ? std::string() : task_id(t.array_id, t.index), std::nullopt});
      if (!t.array_id.empty()) arrays.insert(t.array_id);
    }
  }
  if (seen.empty()) return;
  // squeue first, files second: a task that is gone from squeue wrote its file before it went.
  bool ok = true;
  const auto states = squeue_states(arrays, ok);
  for (auto& s : seen) s.result = read_text(path_of(s.key, ".result.json"));  // outside the lock: a shared FS
  const auto now = Clock::now();
  const auto grace = std::chrono::duration<double>(options_.lost_grace_s);

  std::set<std::string> ask_sacct;
  {
    std::lock_guard lock(mutex_);
    for (const auto& s : seen) {
      const auto found = tasks_.find(s.run_id);
      if (found == tasks_.end()) continue;
      Task& t = found->second;
      const std::int64_t id = s.run_id;
      if (t.phase != Phase::submitted || t.done || t.key != s.key) continue;
      if (s.result) {
        take_result_text(t, *s.result);
        continue;
      }
      if (!ok) continue;  // the controller did not answer: nothing is known to be lost
      const std::string& tid = s.tid;
      const auto it = tid.empty() ? states.end() : states.find(tid);
      if (it != states.end() && !is_terminal(it->second)) {
        if (it->second != t.state) progress_[id] = {id, 0.0, "slurm " + tid + " " + it->second};
        t.state = it->second;
        t.missing_since.reset();
        continue;
      }
      const std::string ended = it != states.end() ? it->second : std::string();
      if (!t.missing_since) {
        t.missing_since = now;
        t.state = ended.empty() ? "GONE" : ended;
        continue;
      }
      if (!ended.empty()) t.state = ended;
      if (now - *t.missing_since >= grace && !tid.empty() && t.state == "GONE") ask_sacct.insert(tid);
    }
  }
  const auto accounted = sacct_states(ask_sacct);
  std::lock_guard lock(mutex_);
  for (auto& [id, t] : tasks_) {
    if (t.phase != Phase::submitted || t.done || !t.missing_since || !ok) continue;
    if (now - *t.missing_since < grace) continue;
    if (take_result_file(t)) continue;  // it showed up during the grace period
    std::string state = t.state;
    if (const auto a = accounted.find(task_id(t.array_id, t.index)); a != accounted.end()) state = a->second;
    if (state == "GONE") state = t.array_id.empty() ? "not submitted" : "unknown: no longer in squeue";
    lost(t, state);
  }
}

}  // namespace soilcal::service
