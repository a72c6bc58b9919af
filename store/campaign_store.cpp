#include "store/campaign_store.hpp"

#include <chrono>

namespace soilcal::store {
namespace {

// Every statement here comes from the connection's cache (Database::cached): prepared once per
// connection, reset with its bindings cleared after each use. Columns are read by name.

void bind_optional(Statement& s, const std::string& name, const std::optional<std::string>& v) {
  if (v) s.bind(name, *v);
  else s.bind_null(name);
}

const std::string kCampaignColumns =
    "SELECT id, name, spec_json, state, current_stage, result_json, error, created_at, updated_at FROM campaigns ";
const std::string kCampaignById = kCampaignColumns + "WHERE id = :id";
const std::string kAllCampaigns = kCampaignColumns + "ORDER BY id";
const std::string kCampaignsIn = kCampaignColumns + "WHERE state = :state ORDER BY id";

CampaignRecord read_campaign(const Statement& s) {
  return {s.column_int("id"),
          s.column_text("name"),
          s.column_text("spec_json"),
          s.column_text("state"),
          s.column_text_or_null("current_stage"),
          s.column_text_or_null("result_json"),
          s.column_text_or_null("error"),
          s.column_double("created_at"),
          s.column_double("updated_at")};
}

const std::string kStageColumns =
    "SELECT id, campaign_id, name, ordinal, state, coalesce(design_json,'') AS design_json, "
    "coalesce(analysis_json,'') AS analysis_json, started_at, finished_at FROM stages ";
const std::string kStagesOf = kStageColumns + "WHERE campaign_id = :c ORDER BY ordinal";
const std::string kStageNamed = kStageColumns + "WHERE campaign_id = :c AND name = :n";

StageRecord read_stage(const Statement& s) {
  return {s.column_int("id"),
          s.column_int("campaign_id"),
          s.column_text("name"),
          static_cast<int>(s.column_int("ordinal")),
          s.column_text("state"),
          s.column_text("design_json"),
          s.column_text("analysis_json"),
          s.column_double("started_at"),
          s.column_double_or_null("finished_at")};
}

const std::string kRunColumns =
    "SELECT r.id AS id, r.campaign_id AS campaign_id, r.point_id AS point_id, p.stage_id AS stage_id, "
    "p.idx AS point_index, r.replicate AS replicate, r.seed AS seed, r.status AS status, r.attempts AS attempts, "
    "r.response AS response, r.wall_s AS wall_s, r.started_at AS started_at, r.finished_at AS finished_at, "
    "r.result_json AS result_json, r.error AS error, r.phase AS phase, r.progress AS progress, "
    "p.coded_json AS coded_json, p.params_json AS params_json, s.name AS stage_name, p.test_json AS test_json "
    "FROM runs r JOIN points p ON p.id = r.point_id JOIN stages s ON s.id = p.stage_id ";
const std::string kQueuedRuns = kRunColumns +
                                "JOIN campaigns c ON c.id = r.campaign_id WHERE r.status = 'queued' AND "
                                "c.state = 'running' ORDER BY r.campaign_id, r.id LIMIT :n";
const std::string kRunsOfStage = kRunColumns + "WHERE p.stage_id = :s ORDER BY p.idx, r.replicate";
const std::string kRunsOfCampaign = kRunColumns + "WHERE r.campaign_id = :c ORDER BY s.ordinal, p.idx, r.replicate";
const std::string kRunById = kRunColumns + "WHERE r.id = :id";
const std::string kIdenticalRun = kRunColumns +
                                  "WHERE p.params_json = :params AND p.test_json = :test AND r.seed = :seed AND "
                                  "r.id != :id AND r.status IN ('done','running') ORDER BY r.status = 'done' DESC, "
                                  "r.id LIMIT 1";
// '{}' is the campaign's own test (its spec's preset, rolling and estimator): the same test only
// within that campaign
const std::string kIdenticalOwnTestRun = kRunColumns +
                                         "WHERE p.params_json = :params AND p.test_json = '{}' AND r.seed = :seed AND "
                                         "r.campaign_id = :c AND r.id != :id AND r.status IN ('done','running') "
                                         "ORDER BY r.status = 'done' DESC, r.id LIMIT 1";

RunRecord read_run(const Statement& s) {
  RunRecord r;
  r.id = s.column_int("id");
  r.campaign_id = s.column_int("campaign_id");
  r.point_id = s.column_int("point_id");
  r.stage_id = s.column_int("stage_id");
  r.point_index = static_cast<int>(s.column_int("point_index"));
  r.replicate = static_cast<int>(s.column_int("replicate"));
  r.seed = s.column_int("seed");
  r.status = s.column_text("status");
  r.attempts = static_cast<int>(s.column_int("attempts"));
  r.response = s.column_double_or_null("response");
  r.wall_s = s.column_double_or_null("wall_s");
  r.started_at = s.column_double_or_null("started_at");
  r.finished_at = s.column_double_or_null("finished_at");
  r.result_json = s.column_text_or_null("result_json");
  r.error = s.column_text_or_null("error");
  r.phase = s.column_text_or_null("phase");
  r.progress = s.column_double("progress");
  r.coded_json = s.column_text("coded_json");
  r.params_json = s.column_text("params_json");
  r.stage_name = s.column_text("stage_name");
  r.test_json = s.column_text("test_json");
  return r;
}

std::vector<RunRecord> read_runs(Statement& s) {
  std::vector<RunRecord> out;
  while (s.step()) out.push_back(read_run(s));
  return out;
}

std::vector<CampaignRecord> read_campaigns(Statement& s) {
  std::vector<CampaignRecord> out;
  while (s.step()) out.push_back(read_campaign(s));
  return out;
}

std::vector<StageRecord> read_stages(Statement& s) {
  std::vector<StageRecord> out;
  while (s.step()) out.push_back(read_stage(s));
  return out;
}

}  // namespace

double now_s() { return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count(); }

std::int64_t CampaignStore::create_campaign(const std::string& name, const std::string& spec_json) {
  Transaction tx(db_);
  db_.cached(
         "INSERT INTO campaigns (name, spec_json, state, created_at, updated_at) "
         "VALUES (:name, :spec, 'queued', :now, :now)")
      ->bind(":name", name)
      .bind(":spec", spec_json)
      .bind(":now", now_s())
      .run();
  const std::int64_t id = db_.last_insert_id();
  db_.cached("INSERT INTO events (campaign_id, at, kind, message) VALUES (:c, :now, 'created', 'campaign queued')")
      ->bind(":c", id)
      .bind(":now", now_s())
      .run();
  tx.commit();
  return id;
}

std::optional<CampaignRecord> CampaignStore::campaign(std::int64_t id) {
  auto s = db_.cached(kCampaignById);
  s->bind(":id", id);
  if (!s->step()) return std::nullopt;
  return read_campaign(*s);
}

std::vector<CampaignRecord> CampaignStore::campaigns() {
  auto s = db_.cached(kAllCampaigns);
  return read_campaigns(*s);
}

std::vector<CampaignRecord> CampaignStore::campaigns_in(const std::string& state) {
  auto s = db_.cached(kCampaignsIn);
  s->bind(":state", state);
  return read_campaigns(*s);
}

CampaignStore::Transition CampaignStore::transition_campaign(std::int64_t id, CampaignState to,
                                                             const std::optional<std::string>& current_stage,
                                                             const std::optional<std::string>& error,
                                                             const std::optional<std::string>& result_json) {
  Transaction tx(db_);
  Transition t;
  {
    auto q = db_.cached("SELECT state FROM campaigns WHERE id = :id");
    q->bind(":id", id);
    if (!q->step()) return t;
    t.from = state_named<CampaignState>(q->column_text("state"));
  }
  if (!t.from || !allowed(*t.from, to)) return t;
  const std::string state = to_string(to);
  {
    auto s = db_.cached(
        "UPDATE campaigns SET state = :state, current_stage = :stage, error = :error, "
        "result_json = coalesce(:result, result_json), updated_at = :now WHERE id = :id");
    s->bind(":state", state).bind(":now", now_s()).bind(":id", id);
    bind_optional(*s, ":stage", current_stage);
    bind_optional(*s, ":error", error);
    bind_optional(*s, ":result", result_json);
    s->run();
  }
  if (is_terminal(to)) t.runs_ended = cancel_runs(id);
  db_.cached("INSERT INTO events (campaign_id, at, kind, message) VALUES (:c, :now, 'state', :m)")
      ->bind(":c", id)
      .bind(":now", now_s())
      .bind(":m", state + (current_stage ? " (" + *current_stage + ")" : std::string()) +
                      (error ? ": " + *error : std::string()))
      .run();
  tx.commit();
  t.applied = true;
  return t;
}

bool CampaignStore::set_campaign_state(std::int64_t id, const std::string& state,
                                       const std::optional<std::string>& current_stage,
                                       const std::optional<std::string>& error) {
  const auto to = state_named<CampaignState>(state);
  if (!to) throw DatabaseError("no campaign state '" + state + "'");
  return transition_campaign(id, *to, current_stage, error).applied;
}

void CampaignStore::set_campaign_result(std::int64_t id, const std::string& result_json) {
  db_.cached("UPDATE campaigns SET result_json = :r, updated_at = :now WHERE id = :id")
      ->bind(":r", result_json)
      .bind(":now", now_s())
      .bind(":id", id)
      .run();
}

bool CampaignStore::delete_campaign(std::int64_t id) {
  Transaction tx(db_);
  db_.cached("DELETE FROM campaigns WHERE id = :id")->bind(":id", id).run();
  const bool deleted = db_.changes() > 0;
  tx.commit();
  return deleted;
}

void CampaignStore::add_event(std::int64_t campaign_id, const std::string& kind, const std::string& message) {
  db_.cached(
         "INSERT INTO events (campaign_id, at, kind, message) SELECT :c, :now, :k, :m "
         "WHERE EXISTS (SELECT 1 FROM campaigns WHERE id = :c)")
      ->bind(":c", campaign_id)
      .bind(":now", now_s())
      .bind(":k", kind)
      .bind(":m", message)
      .run();
}

std::vector<EventRecord> CampaignStore::events(std::int64_t campaign_id, int limit) {
  auto s = db_.cached("SELECT id, at, kind, message FROM events WHERE campaign_id = :c ORDER BY id DESC LIMIT :n");
  s->bind(":c", campaign_id).bind(":n", std::int64_t{limit});
  std::vector<EventRecord> out;
  while (s->step())
    out.push_back({s->column_int("id"), s->column_double("at"), s->column_text("kind"), s->column_text("message")});
  return out;
}

std::optional<std::int64_t> CampaignStore::create_stage(std::int64_t campaign_id, const std::string& name,
                                                        const std::string& design_json,
                                                        const std::vector<NewPoint>& points) {
  Transaction tx(db_);
  if (campaign_state(campaign_id) != CampaignState::running) return std::nullopt;
  const std::int64_t stage_id = insert_stage(campaign_id, name, design_json, points);
  tx.commit();
  return stage_id;
}

std::optional<std::int64_t> CampaignStore::reopen_with_stage(std::int64_t campaign_id, const std::string& name,
                                                             const std::string& design_json,
                                                             const std::vector<NewPoint>& points) {
  Transaction tx(db_);
  if (campaign_state(campaign_id) != CampaignState::done) return std::nullopt;
  db_.cached("UPDATE campaigns SET state = :state, updated_at = :now WHERE id = :c")
      ->bind(":state", to_string(CampaignState::running))
      .bind(":now", now_s())
      .bind(":c", campaign_id)
      .run();
  const std::int64_t stage_id = insert_stage(campaign_id, name, design_json, points);
  tx.commit();
  return stage_id;
}

std::optional<CampaignState> CampaignStore::campaign_state(std::int64_t campaign_id) {
  auto state = db_.cached("SELECT state FROM campaigns WHERE id = :c");
  state->bind(":c", campaign_id);
  if (!state->step()) return std::nullopt;
  return state_named<CampaignState>(state->column_text("state"));
}

std::int64_t CampaignStore::insert_stage(std::int64_t campaign_id, const std::string& name,
                                         const std::string& design_json, const std::vector<NewPoint>& points) {
  std::int64_t ordinal = 0;
  {
    auto ord = db_.cached("SELECT count(*) AS n FROM stages WHERE campaign_id = :c");
    ord->bind(":c", campaign_id);
    ord->step();
    ordinal = ord->column_int("n");
  }
  db_.cached(
         "INSERT INTO stages (campaign_id, name, ordinal, state, design_json, started_at) "
         "VALUES (:c, :name, :ord, 'running', :design, :now)")
      ->bind(":c", campaign_id)
      .bind(":name", name)
      .bind(":ord", ordinal)
      .bind(":design", design_json)
      .bind(":now", now_s())
      .run();
  const std::int64_t stage_id = db_.last_insert_id();
  insert_points(campaign_id, stage_id, points);
  db_.cached("UPDATE campaigns SET current_stage = :name, updated_at = :now WHERE id = :c")
      ->bind(":name", name)
      .bind(":now", now_s())
      .bind(":c", campaign_id)
      .run();
  db_.cached("INSERT INTO events (campaign_id, at, kind, message) VALUES (:c, :now, 'stage', :m)")
      ->bind(":c", campaign_id)
      .bind(":now", now_s())
      .bind(":m", "stage " + name + " started with " + std::to_string(points.size()) + " points")
      .run();
  return stage_id;
}

void CampaignStore::insert_points(std::int64_t campaign_id, std::int64_t stage_id,
                                  const std::vector<NewPoint>& points) {
  auto point = db_.cached(
      "INSERT INTO points (campaign_id, stage_id, idx, coded_json, params_json, test_json) "
      "VALUES (:c, :s, :i, :coded, :params, :test)");
  auto run = db_.cached(
      "INSERT INTO runs (campaign_id, point_id, replicate, seed, status) "
      "VALUES (:c, :p, :r, :seed, 'queued')");
  for (std::size_t i = 0; i < points.size(); ++i) {
    point->bind(":c", campaign_id)
        .bind(":s", stage_id)
        .bind(":i", static_cast<std::int64_t>(i))
        .bind(":coded", points[i].coded_json)
        .bind(":params", points[i].params_json)
        .bind(":test", points[i].test_json)
        .run();
    const std::int64_t point_id = db_.last_insert_id();
    for (std::size_t r = 0; r < points[i].replicate_seeds.size(); ++r)
      run->bind(":c", campaign_id)
          .bind(":p", point_id)
          .bind(":r", static_cast<std::int64_t>(r))
          .bind(":seed", points[i].replicate_seeds[r])
          .run();
  }
}

std::vector<StageRecord> CampaignStore::stages(std::int64_t campaign_id) {
  auto s = db_.cached(kStagesOf);
  s->bind(":c", campaign_id);
  return read_stages(*s);
}

std::optional<StageRecord> CampaignStore::stage(std::int64_t campaign_id, const std::string& name) {
  auto s = db_.cached(kStageNamed);
  s->bind(":c", campaign_id).bind(":n", name);
  if (!s->step()) return std::nullopt;
  return read_stage(*s);
}

void CampaignStore::finish_stage(std::int64_t stage_id, const std::string& state, const std::string& analysis_json) {
  db_.cached("UPDATE stages SET state = :state, analysis_json = :a, finished_at = :now WHERE id = :id")
      ->bind(":state", state)
      .bind(":a", analysis_json)
      .bind(":now", now_s())
      .bind(":id", stage_id)
      .run();
}

void CampaignStore::add_measurement(std::int64_t campaign_id, const std::string& test, const std::string& data_json) {
  Transaction tx(db_);
  db_.cached("INSERT INTO measurements (campaign_id, test, data_json, created_at) VALUES (:c, :t, :d, :now)")
      ->bind(":c", campaign_id)
      .bind(":t", test)
      .bind(":d", data_json)
      .bind(":now", now_s())
      .run();
  db_.cached("INSERT INTO events (campaign_id, at, kind, message) VALUES (:c, :now, 'measurement', :m)")
      ->bind(":c", campaign_id)
      .bind(":now", now_s())
      .bind(":m", "measured " + test + " data received")
      .run();
  tx.commit();
}

std::vector<std::pair<std::string, std::string>> CampaignStore::measurements(std::int64_t campaign_id) {
  auto s = db_.cached(
      "SELECT test, data_json FROM measurements m WHERE campaign_id = :c AND id = "
      "(SELECT max(id) FROM measurements WHERE campaign_id = m.campaign_id AND test = m.test) ORDER BY test");
  s->bind(":c", campaign_id);
  std::vector<std::pair<std::string, std::string>> out;
  while (s->step()) out.emplace_back(s->column_text("test"), s->column_text("data_json"));
  return out;
}

void CampaignStore::save_solutions(std::int64_t campaign_id, const std::vector<std::string>& solution_json) {
  Transaction tx(db_);
  db_.cached("DELETE FROM solutions WHERE campaign_id = :c")->bind(":c", campaign_id).run();
  auto ins = db_.cached("INSERT INTO solutions (campaign_id, rank, solution_json) VALUES (:c, :r, :j)");
  for (std::size_t i = 0; i < solution_json.size(); ++i)
    ins->bind(":c", campaign_id).bind(":r", static_cast<std::int64_t>(i + 1)).bind(":j", solution_json[i]).run();
  tx.commit();
}

std::vector<std::string> CampaignStore::solutions(std::int64_t campaign_id) {
  auto s = db_.cached("SELECT solution_json FROM solutions WHERE campaign_id = :c ORDER BY rank");
  s->bind(":c", campaign_id);
  std::vector<std::string> out;
  while (s->step()) out.push_back(s->column_text("solution_json"));
  return out;
}

std::vector<RunRecord> CampaignStore::queued_runs(int limit) {
  auto s = db_.cached(kQueuedRuns);
  s->bind(":n", std::int64_t{limit});
  return read_runs(*s);
}

std::vector<RunRecord> CampaignStore::runs_of_stage(std::int64_t stage_id) {
  auto s = db_.cached(kRunsOfStage);
  s->bind(":s", stage_id);
  return read_runs(*s);
}

std::vector<RunRecord> CampaignStore::runs_of_campaign(std::int64_t campaign_id) {
  auto s = db_.cached(kRunsOfCampaign);
  s->bind(":c", campaign_id);
  return read_runs(*s);
}

std::optional<RunRecord> CampaignStore::run(std::int64_t run_id) {
  auto s = db_.cached(kRunById);
  s->bind(":id", run_id);
  if (!s->step()) return std::nullopt;
  return read_run(*s);
}

bool CampaignStore::start_run(std::int64_t run_id) {
  db_.cached(
         "UPDATE runs SET status = 'running', attempts = attempts + 1, started_at = :now, progress = 0, "
         "phase = 'starting' WHERE id = :id AND status = 'queued'")
      ->bind(":now", now_s())
      .bind(":id", run_id)
      .run();
  return db_.changes() == 1;
}

std::optional<RunRecord> CampaignStore::identical_run(const RunRecord& run) {
  const bool own_test = run.test_json == "{}";
  auto q = db_.cached(own_test ? kIdenticalOwnTestRun : kIdenticalRun);
  q->bind(":params", run.params_json).bind(":seed", run.seed).bind(":id", run.id);
  if (own_test) q->bind(":c", run.campaign_id);
  else q->bind(":test", run.test_json);
  if (!q->step()) return std::nullopt;
  return read_run(*q);
}

bool CampaignStore::finish_run(std::int64_t run_id, double response, const std::string& result_json, double wall_s) {
  db_.cached(
         "UPDATE runs SET status = 'done', response = :y, result_json = :r, wall_s = :w, finished_at = :now, "
         "progress = 1, phase = 'done', error = NULL WHERE id = :id AND status = 'running'")
      ->bind(":y", response)
      .bind(":r", result_json)
      .bind(":w", wall_s)
      .bind(":now", now_s())
      .bind(":id", run_id)
      .run();
  return db_.changes() == 1;
}

std::string CampaignStore::fail_run(std::int64_t run_id, const std::string& error, std::int64_t new_seed,
                                    int max_retries) {
  Transaction tx(db_);
  int attempts = 0;
  std::int64_t campaign_id = 0;
  {
    auto q = db_.cached("SELECT attempts, campaign_id FROM runs WHERE id = :id AND status = 'running'");
    q->bind(":id", run_id);
    if (!q->step()) return "unchanged";
    attempts = static_cast<int>(q->column_int("attempts"));
    campaign_id = q->column_int("campaign_id");
  }
  const bool retry = attempts <= max_retries;
  if (retry)
    db_.cached("UPDATE runs SET status = 'queued', seed = :seed, error = :e, progress = 0, phase = NULL WHERE id = :id")
        ->bind(":seed", new_seed)
        .bind(":e", error)
        .bind(":id", run_id)
        .run();
  else
    db_.cached("UPDATE runs SET status = 'failed', error = :e, finished_at = :now, phase = NULL WHERE id = :id")
        ->bind(":e", error)
        .bind(":now", now_s())
        .bind(":id", run_id)
        .run();
  db_.cached("INSERT INTO events (campaign_id, at, kind, message) VALUES (:c, :now, 'run_failed', :m)")
      ->bind(":c", campaign_id)
      .bind(":now", now_s())
      .bind(":m", "run " + std::to_string(run_id) + " attempt " + std::to_string(attempts) + " failed: " + error +
                      (retry ? " (retrying with seed " + std::to_string(new_seed) + ")" : " (giving up)"))
      .run();
  tx.commit();
  return to_string(retry ? RunState::queued : RunState::failed);
}

void CampaignStore::set_progress(std::int64_t run_id, double fraction, const std::string& phase) {
  db_.cached("UPDATE runs SET progress = :f, phase = :p WHERE id = :id AND status = 'running'")
      ->bind(":f", fraction)
      .bind(":p", phase)
      .bind(":id", run_id)
      .run();
}

int CampaignStore::requeue_in_flight() {
  Transaction tx(db_);
  std::vector<std::pair<std::int64_t, std::int64_t>> counts;
  {
    auto per_campaign =
        db_.cached("SELECT campaign_id, count(*) AS n FROM runs WHERE status = 'running' GROUP BY campaign_id");
    while (per_campaign->step())
      counts.emplace_back(per_campaign->column_int("campaign_id"), per_campaign->column_int("n"));
  }
  db_.cached("UPDATE runs SET status = 'queued', progress = 0, phase = NULL WHERE status = 'running'")->run();
  const int n = db_.changes();
  auto event = db_.cached("INSERT INTO events (campaign_id, at, kind, message) VALUES (:c, :now, 'restart', :m)");
  for (const auto& [campaign, count] : counts)
    event->bind(":c", campaign)
        .bind(":now", now_s())
        .bind(":m", std::to_string(count) + " runs in flight at the last stop re-queued after a restart")
        .run();
  tx.commit();
  return n;
}

int CampaignStore::cancel_runs(std::int64_t campaign_id) {
  db_.cached(
         "UPDATE runs SET status = 'cancelled', finished_at = :now "
         "WHERE campaign_id = :c AND status IN ('queued', 'running')")
      ->bind(":now", now_s())
      .bind(":c", campaign_id)
      .run();
  return db_.changes();
}

RunCounts CampaignStore::run_counts(std::int64_t campaign_id, std::optional<std::int64_t> stage_id) {
  auto s =
      db_.cached(stage_id ? "SELECT r.status AS status, count(*) AS n FROM runs r JOIN points p ON p.id = r.point_id "
                            "WHERE r.campaign_id = :c AND p.stage_id = :s GROUP BY r.status"
                          : "SELECT status, count(*) AS n FROM runs WHERE campaign_id = :c GROUP BY status");
  s->bind(":c", campaign_id);
  if (stage_id) s->bind(":s", *stage_id);
  RunCounts c;
  while (s->step()) {
    const auto st = state_named<RunState>(s->column_text("status"));
    const int n = static_cast<int>(s->column_int("n"));
    if (!st) continue;  // the CHECK constraint allows no other
    switch (*st) {
      case RunState::queued: c.queued = n; break;
      case RunState::running: c.running = n; break;
      case RunState::done: c.done = n; break;
      case RunState::failed: c.failed = n; break;
      case RunState::cancelled: c.cancelled = n; break;
    }
  }
  return c;
}

std::optional<double> CampaignStore::mean_run_wall_s(std::int64_t campaign_id) {
  auto s = db_.cached("SELECT avg(wall_s) AS mean_wall_s FROM runs WHERE campaign_id = :c AND status = 'done'");
  s->bind(":c", campaign_id);
  s->step();
  return s->column_double_or_null("mean_wall_s");
}

}  // namespace soilcal::store
