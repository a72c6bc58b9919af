#include "service/pipeline/orchestrator.hpp"

#include <algorithm>
#include <chrono>
#include <iostream>
#include <set>

#include "service/pipeline/stage_registry.hpp"
#include "store/schema.hpp"

namespace soilcal::service {
using nlohmann::json;

namespace {

// The outermost guard of the background thread: one campaign's error (a deleted campaign, a
// full disk, a bug) is logged and the loop goes on with the others.
template <class F>
void guarded(const std::string& what, F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    std::cerr << "soilcal: orchestrator: " << what << ": " << e.what() << std::endl;
  } catch (...) {
    std::cerr << "soilcal: orchestrator: " << what << ": unknown exception" << std::endl;
  }
}

}  // namespace

Orchestrator::Orchestrator(const std::string& db_path, std::map<std::string, Executor*> executors)
    : db_(store::open_store(db_path)), store_(db_), executors_(std::move(executors)) {
  store_.requeue_in_flight();  // a previous process died with these runs in flight
}

Orchestrator::~Orchestrator() { stop(); }

void Orchestrator::start() {
  thread_ = std::thread([this] {
    while (!stopping_) {
      guarded("tick", [&] { tick(); });
      std::unique_lock lock(mutex_);
      wake_.wait_for(lock, std::chrono::milliseconds(100), [&] { return woken_ || stopping_.load(); });
      woken_ = false;
    }
  });
}

void Orchestrator::stop() {
  stopping_ = true;
  wake();
  if (thread_.joinable()) thread_.join();
}

void Orchestrator::wake() {
  {
    std::lock_guard lock(mutex_);
    woken_ = true;
  }
  wake_.notify_all();
}

void Orchestrator::tick() {
  guarded("starting queued campaigns", [&] { start_queued_campaigns(); });
  guarded("collecting results", [&] { collect(); });
  for (const auto& c : store_.campaigns_in(store::to_string(store::CampaignState::running)))
    guarded("campaign " + std::to_string(c.id), [&] { advance(c); });
  guarded("dispatching runs", [&] { dispatch(); });
}

void Orchestrator::start_queued_campaigns() {
  // Refused (and skipped) by the store for a campaign cancelled since it was listed.
  for (const auto& c : store_.campaigns_in(store::to_string(store::CampaignState::queued)))
    store_.transition_campaign(c.id, store::CampaignState::running, std::nullopt);
}

void Orchestrator::dispatch() {
  // Cancelled or deleted campaigns: stop their jobs.
  for (const auto& [run_id, f] : in_flight_) {
    const auto c = store_.campaign(f.campaign_id);
    if (!c || c->state != store::to_string(store::CampaignState::running)) f.executor->cancel(run_id);
  }
  int slots = 0;
  for (const auto& [name, e] : executors_) slots += e->free_slots();
  if (slots <= 0) return;
  std::map<std::int64_t, CampaignSpec> specs;
  std::set<std::int64_t> refused;  // campaigns failed in this pass: skip their other runs
  // Look past the first `slots` runs: some may be waiting for a running twin (below).
  for (const auto& run : store_.queued_runs(4 * slots + 8)) {
    if (refused.count(run.campaign_id)) continue;
    if (!specs.count(run.campaign_id)) {
      const auto c = store_.campaign(run.campaign_id);
      if (!c) continue;  // deleted since the runs were listed
      specs.emplace(run.campaign_id, std::get<CampaignSpec>(parse_campaign_spec(json::parse(c->spec_json))));
    }
    const CampaignSpec& spec = specs.at(run.campaign_id);
    const auto e = executors_.find(spec.execution.executor);
    if (e == executors_.end()) {
      const auto c = store_.campaign(run.campaign_id);
      if (c)
        finish(*c, store::CampaignState::failed, nullptr,
               "this service has no '" + spec.execution.executor + "' executor");
      refused.insert(run.campaign_id);
      continue;
    }
    // A rig is deterministic in (parameters, test, seed): reuse a finished twin's result, and
    // wait for a running twin rather than simulate the same thing twice.
    if (const auto twin = store_.identical_run(run)) {
      if (twin->status == store::to_string(store::RunState::running)) continue;
      if (store_.start_run(run.id)) {
        store_.finish_run(run.id, *twin->response, twin->result_json.value_or("{}"), 0.0);
        store_.add_event(run.campaign_id, "cached",
                         "run " + std::to_string(run.id) + " reused the result of run " + std::to_string(twin->id) +
                             " (same parameters, test and seed)");
      }
      continue;
    }
    if (e->second->free_slots() <= 0 || !store_.start_run(run.id)) continue;
    const json test = json::parse(run.test_json);
    PointJob job;
    job.run_id = run.id;
    job.campaign_id = run.campaign_id;
    job.rig = test.value("rig", spec.rig);
    job.preset = test.value("preset", spec.preset);
    job.aor_estimator = test.value("estimator", spec.target.aor_estimator);
    job.rolling = test.value("rolling", spec.rolling);
    job.shear_rig = test.value("shear_rig", std::string());
    job.normal_stress_kPa = test.value("normal_stress_kPa", 0.0);
    job.depth_m = test.value("depth_m", 0.0);
    job.speed_m_s = test.value("speed_m_s", 0.0);
    job.tool = test.value("tool", json());
    job.parameters = json::parse(run.params_json);
    job.seed = static_cast<std::uint64_t>(run.seed);
    job.time_limit_s = spec.execution.time_limit_s;
    job.attempt = run.attempts + 1;  // start_run counts this attempt in the store
    in_flight_[run.id] = {run.campaign_id, e->second};
    e->second->submit(std::move(job));
  }
}

void Orchestrator::collect() {
  for (const auto& [name, executor] : executors_) {
    for (const auto& p : executor->take_progress()) store_.set_progress(p.run_id, p.fraction, p.phase);
    for (const auto& r : executor->take_results()) {
      in_flight_.erase(r.run_id);
      if (r.ok) {
        store_.finish_run(r.run_id, r.response, r.result.dump(), r.wall_s);
        continue;
      }
      const auto run = store_.run(r.run_id);
      if (!run || run->status != store::to_string(store::RunState::running))
        continue;  // cancelled meanwhile: nothing to record
      const auto c = store_.campaign(run->campaign_id);
      if (!c) continue;
      const int retries = std::get<CampaignSpec>(parse_campaign_spec(json::parse(c->spec_json))).execution.retries;
      store_.fail_run(r.run_id, r.error,
                      static_cast<std::int64_t>(retry_seed(static_cast<std::uint64_t>(run->seed), run->attempts)),
                      retries);
    }
  }
}

Measurements Orchestrator::campaign_measurements(std::int64_t campaign_id, const CampaignSpec& spec) {
  // Posted measurements win over those given with the spec.
  Measurements m = measurements_from_documents(store_.measurements(campaign_id));
  if (m.direct_shear.empty() && m.aor_deg.empty() && !spec.measurements.is_null()) {
    const auto parsed = parse_measurements(spec.measurements);
    if (const auto* ok = std::get_if<Measurements>(&parsed)) m = *ok;
  }
  return m;
}

void Orchestrator::finish(const store::CampaignRecord& c, store::CampaignState state, const json& result,
                          const std::optional<std::string>& error) {
  // One transaction; refused if the campaign was cancelled or deleted meanwhile (a cancel stays).
  store_.transition_campaign(c.id, state, c.current_stage, error,
                             result.is_null() ? std::nullopt : std::optional<std::string>(result.dump()));
}

void Orchestrator::finish_done(const store::CampaignRecord& c, const CampaignSpec& spec) {
  finish(c, store::CampaignState::done, campaign_result(c, spec, CampaignHistory(store_.stages(c.id))), std::nullopt);
}

void Orchestrator::create(const store::CampaignRecord& c, const StagePlan& plan) {
  store_.create_stage(c.id, stage_name(plan.id), plan.design.dump(), plan.points);
}

bool Orchestrator::analyse_finished(const store::CampaignRecord& c, const CampaignSpec& spec,
                                    const std::vector<store::StageRecord>& stages, store::StageRecord& last) {
  const store::RunCounts counts = store_.run_counts(c.id, last.id);
  if (counts.queued + counts.running > 0) return false;
  // Cancelled since it was listed: its runs ended unfinished, there is nothing to analyse.
  const auto now = store_.campaign(c.id);
  if (!now || now->state != store::to_string(store::CampaignState::running)) return false;
  const auto runs = store_.runs_of_stage(last.id);
  const CampaignHistory history(stages);
  const StageContext context{spec, history, last, runs, [&] { return campaign_measurements(c.id, spec); }};
  // Points that failed after their retries are reported with the analysis; the stage goes on
  // with the points that ran, and fails only if its analysis cannot be made without them.
  StageAnalysis a = stage_definition(last).analyse(context);
  if (counts.failed > 0) {
    json errors = json::array();
    for (const auto& r : runs)
      if (r.status == store::to_string(store::RunState::failed))
        errors.push_back({{"run_id", r.id}, {"point", r.point_index}, {"error", r.error.value_or("")}});
    a.analysis["failed_runs"] = errors;
    a.message += " (" + std::to_string(counts.failed) + " runs failed after retries and were left out)";
  }
  const auto state = a.failed ? store::StageState::failed : store::StageState::done;
  store_.finish_stage(last.id, store::to_string(state), a.analysis.dump());
  store_.add_event(c.id, a.failed ? "error" : "analysis", a.message);
  if (a.failed) {
    finish(c, store::CampaignState::failed, nullptr, a.message);
    return false;
  }
  last.state = store::to_string(state);
  last.analysis_json = a.analysis.dump();
  return true;
}

void Orchestrator::advance(const store::CampaignRecord& c) {
  const CampaignSpec spec = std::get<CampaignSpec>(parse_campaign_spec(json::parse(c.spec_json)));
  try {
    auto stages = store_.stages(c.id);
    if (stages.empty()) {
      const auto first = first_stage(spec, campaign_measurements(c.id, spec));
      if (const auto* why = std::get_if<std::string>(&first))
        return finish(c, store::CampaignState::failed, nullptr, *why);
      return create(c, std::get<StagePlan>(first));
    }
    store::StageRecord& last = stages.back();
    if (last.state == store::to_string(store::StageState::running) && !analyse_finished(c, spec, stages, last)) return;
    if (last.state != store::to_string(store::StageState::done)) return;
    // A tillage stage is a side trip from a finished campaign: what follows it is what follows
    // the stage before it (nothing, or the validation when measurements arrived meanwhile).
    const auto basis = std::find_if(stages.rbegin(), stages.rend(), [](const store::StageRecord& s) {
      return !CampaignHistory::is(s, StageKind::tillage);
    });
    const store::StageRecord& from = basis == stages.rend() ? last : *basis;
    const auto runs = store_.runs_of_stage(from.id);
    const CampaignHistory history(stages);
    const StageContext context{spec, history, from, runs, [&] { return campaign_measurements(c.id, spec); }};
    const NextStage next = stage_definition(from).next(context);
    if (!next.solutions.empty()) store_.save_solutions(c.id, next.solutions);
    if (next.event) store_.add_event(c.id, "verification", *next.event);
    if (!next.plan) return finish_done(c, spec);
    create(c, *next.plan);
  } catch (const std::exception& e) {
    finish(c, store::CampaignState::failed, nullptr, std::string("pipeline error: ") + e.what());
  }
}

}  // namespace soilcal::service
