#include "store/campaign_store.hpp"

#include <chrono>

namespace soilcal::store {
namespace {

std::optional<std::string> text_or_null(const Statement& s, int i) {
  if (s.column_is_null(i)) return std::nullopt;
  return s.column_text(i);
}
std::optional<double> real_or_null(const Statement& s, int i) {
  if (s.column_is_null(i)) return std::nullopt;
  return s.column_double(i);
}
void bind_optional(Statement& s, const std::string& name, const std::optional<std::string>& v) {
  if (v) s.bind(name, *v);
  else s.bind_null(name);
}

const char* kCampaignColumns =
    "SELECT id, name, spec_json, state, current_stage, result_json, error, created_at, updated_at FROM campaigns ";

CampaignRecord read_campaign(const Statement& s) {
  return {s.column_int(0), s.column_text(1), s.column_text(2), s.column_text(3), text_or_null(s, 4),
          text_or_null(s, 5), text_or_null(s, 6), s.column_double(7), s.column_double(8)};
}

const char* kStageColumns =
    "SELECT id, campaign_id, name, ordinal, state, coalesce(design_json,''), coalesce(analysis_json,''), "
    "started_at, finished_at FROM stages ";

StageRecord read_stage(const Statement& s) {
  return {s.column_int(0), s.column_int(1), s.column_text(2), static_cast<int>(s.column_int(3)), s.column_text(4),
          s.column_text(5), s.column_text(6), s.column_double(7), real_or_null(s, 8)};
}

const char* kRunColumns =
    "SELECT r.id, r.campaign_id, r.point_id, p.stage_id, p.idx, r.replicate, r.seed, r.status, r.attempts, "
    "r.response, r.wall_s, r.started_at, r.finished_at, r.result_json, r.error, r.phase, r.progress, "
    "p.coded_json, p.params_json, s.name, p.test_json "
    "FROM runs r JOIN points p ON p.id = r.point_id JOIN stages s ON s.id = p.stage_id ";

RunRecord read_run(const Statement& s) {
  RunRecord r;
  r.id = s.column_int(0);
  r.campaign_id = s.column_int(1);
  r.point_id = s.column_int(2);
  r.stage_id = s.column_int(3);
  r.point_index = static_cast<int>(s.column_int(4));
  r.replicate = static_cast<int>(s.column_int(5));
  r.seed = s.column_int(6);
  r.status = s.column_text(7);
  r.attempts = static_cast<int>(s.column_int(8));
  r.response = real_or_null(s, 9);
  r.wall_s = real_or_null(s, 10);
  r.started_at = real_or_null(s, 11);
  r.finished_at = real_or_null(s, 12);
  r.result_json = text_or_null(s, 13);
  r.error = text_or_null(s, 14);
  r.phase = text_or_null(s, 15);
  r.progress = s.column_double(16);
  r.coded_json = s.column_text(17);
  r.params_json = s.column_text(18);
  r.stage_name = s.column_text(19);
  r.test_json = s.column_text(20);
  return r;
}

std::vector<RunRecord> read_runs(Statement& s) {
  std::vector<RunRecord> out;
  while (s.step()) out.push_back(read_run(s));
  return out;
}

}  // namespace

double now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::int64_t CampaignStore::create_campaign(const std::string& name, const std::string& spec_json) {
  Transaction tx(db_);
  db_.prepare("INSERT INTO campaigns (name, spec_json, state, created_at, updated_at) "
              "VALUES (:name, :spec, 'queued', :now, :now)")
      .bind(":name", name).bind(":spec", spec_json).bind(":now", now_s()).run();
  const std::int64_t id = db_.last_insert_id();
  db_.prepare("INSERT INTO events (campaign_id, at, kind, message) VALUES (:c, :now, 'created', 'campaign queued')")
      .bind(":c", id).bind(":now", now_s()).run();
  tx.commit();
  return id;
}

std::optional<CampaignRecord> CampaignStore::campaign(std::int64_t id) {
  auto s = db_.prepare(std::string(kCampaignColumns) + "WHERE id = :id");
  s.bind(":id", id);
  if (!s.step()) return std::nullopt;
  return read_campaign(s);
}

std::vector<CampaignRecord> CampaignStore::campaigns() {
  auto s = db_.prepare(std::string(kCampaignColumns) + "ORDER BY id");
  std::vector<CampaignRecord> out;
  while (s.step()) out.push_back(read_campaign(s));
  return out;
}

std::vector<CampaignRecord> CampaignStore::campaigns_in(const std::string& state) {
  auto s = db_.prepare(std::string(kCampaignColumns) + "WHERE state = :state ORDER BY id");
  s.bind(":state", state);
  std::vector<CampaignRecord> out;
  while (s.step()) out.push_back(read_campaign(s));
  return out;
}

CampaignStore::Transition CampaignStore::transition_campaign(std::int64_t id, CampaignState to,
                                                            const std::optional<std::string>& current_stage,
                                                            const std::optional<std::string>& error,
                                                            const std::optional<std::string>& result_json) {
  Transaction tx(db_);
  auto q = db_.prepare("SELECT state FROM campaigns WHERE id = :id");
  q.bind(":id", id);
  Transition t;
  if (!q.step()) return t;
  t.from = state_named<CampaignState>(q.column_text(0));
  q.reset();
  if (!t.from || !allowed(*t.from, to)) return t;
  const std::string state = to_string(to);
  auto s = db_.prepare("UPDATE campaigns SET state = :state, current_stage = :stage, error = :error, "
                       "result_json = coalesce(:result, result_json), updated_at = :now WHERE id = :id");
  s.bind(":state", state).bind(":now", now_s()).bind(":id", id);
  bind_optional(s, ":stage", current_stage);
  bind_optional(s, ":error", error);
  bind_optional(s, ":result", result_json);
  s.run();
  if (is_terminal(to)) t.runs_ended = cancel_runs(id);
  db_.prepare("INSERT INTO events (campaign_id, at, kind, message) VALUES (:c, :now, 'state', :m)")
      .bind(":c", id).bind(":now", now_s())
      .bind(":m", state + (current_stage ? " (" + *current_stage + ")" : std::string()) + (error ? ": " + *error : std::string()))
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
  db_.prepare("UPDATE campaigns SET result_json = :r, updated_at = :now WHERE id = :id")
      .bind(":r", result_json).bind(":now", now_s()).bind(":id", id).run();
}

bool CampaignStore::delete_campaign(std::int64_t id) {
  Transaction tx(db_);
  db_.prepare("DELETE FROM campaigns WHERE id = :id").bind(":id", id).run();
  const bool deleted = db_.changes() > 0;
  tx.commit();
  return deleted;
}

void CampaignStore::add_event(std::int64_t campaign_id, const std::string& kind, const std::string& message) {
  db_.prepare("INSERT INTO events (campaign_id, at, kind, message) SELECT :c, :now, :k, :m "
              "WHERE EXISTS (SELECT 1 FROM campaigns WHERE id = :c)")
      .bind(":c", campaign_id).bind(":now", now_s()).bind(":k", kind).bind(":m", message).run();
}

std::vector<EventRecord> CampaignStore::events(std::int64_t campaign_id, int limit) {
  auto s = db_.prepare("SELECT id, at, kind, message FROM events WHERE campaign_id = :c ORDER BY id DESC LIMIT :n");
  s.bind(":c", campaign_id).bind(":n", std::int64_t{limit});
  std::vector<EventRecord> out;
  while (s.step()) out.push_back({s.column_int(0), s.column_double(1), s.column_text(2), s.column_text(3)});
  return out;
}

std::optional<std::int64_t> CampaignStore::create_stage(std::int64_t campaign_id, const std::string& name,
                                                        const std::string& design_json, const std::vector<NewPoint>& points) {
  Transaction tx(db_);
  auto state = db_.prepare("SELECT state FROM campaigns WHERE id = :c");
  state.bind(":c", campaign_id);
  if (!state.step() || state_named<CampaignState>(state.column_text(0)) != CampaignState::running) return std::nullopt;
  state.reset();
  auto ord = db_.prepare("SELECT count(*) FROM stages WHERE campaign_id = :c");
  ord.bind(":c", campaign_id);
  ord.step();
  const std::int64_t ordinal = ord.column_int(0);
  db_.prepare("INSERT INTO stages (campaign_id, name, ordinal, state, design_json, started_at) "
              "VALUES (:c, :name, :ord, 'running', :design, :now)")
      .bind(":c", campaign_id).bind(":name", name).bind(":ord", ordinal).bind(":design", design_json)
      .bind(":now", now_s()).run();
  const std::int64_t stage_id = db_.last_insert_id();
  auto point = db_.prepare("INSERT INTO points (campaign_id, stage_id, idx, coded_json, params_json, test_json) "
                           "VALUES (:c, :s, :i, :coded, :params, :test)");
  auto run = db_.prepare("INSERT INTO runs (campaign_id, point_id, replicate, seed, status) "
                         "VALUES (:c, :p, :r, :seed, 'queued')");
  for (std::size_t i = 0; i < points.size(); ++i) {
    point.bind(":c", campaign_id).bind(":s", stage_id).bind(":i", static_cast<std::int64_t>(i))
        .bind(":coded", points[i].coded_json).bind(":params", points[i].params_json)
        .bind(":test", points[i].test_json).run();
    const std::int64_t point_id = db_.last_insert_id();
    for (std::size_t r = 0; r < points[i].replicate_seeds.size(); ++r)
      run.bind(":c", campaign_id).bind(":p", point_id).bind(":r", static_cast<std::int64_t>(r))
          .bind(":seed", points[i].replicate_seeds[r]).run();
  }
  db_.prepare("UPDATE campaigns SET current_stage = :name, updated_at = :now WHERE id = :c")
      .bind(":name", name).bind(":now", now_s()).bind(":c", campaign_id).run();
  db_.prepare("INSERT INTO events (campaign_id, at, kind, message) VALUES (:c, :now, 'stage', :m)")
      .bind(":c", campaign_id).bind(":now", now_s())
      .bind(":m", "stage " + name + " started with " + std::to_string(points.size()) + " points").run();
  tx.commit();
  return stage_id;
}

std::vector<StageRecord> CampaignStore::stages(std::int64_t campaign_id) {
  auto s = db_.prepare(std::string(kStageColumns) + "WHERE campaign_id = :c ORDER BY ordinal");
  s.bind(":c", campaign_id);
  std::vector<StageRecord> out;
  while (s.step()) out.push_back(read_stage(s));
  return out;
}

std::optional<StageRecord> CampaignStore::stage(std::int64_t campaign_id, const std::string& name) {
  auto s = db_.prepare(std::string(kStageColumns) + "WHERE campaign_id = :c AND name = :n");
  s.bind(":c", campaign_id).bind(":n", name);
  if (!s.step()) return std::nullopt;
  return read_stage(s);
}

void CampaignStore::finish_stage(std::int64_t stage_id, const std::string& state, const std::string& analysis_json) {
  db_.prepare("UPDATE stages SET state = :state, analysis_json = :a, finished_at = :now WHERE id = :id")
      .bind(":state", state).bind(":a", analysis_json).bind(":now", now_s()).bind(":id", stage_id).run();
}

void CampaignStore::add_measurement(std::int64_t campaign_id, const std::string& test, const std::string& data_json) {
  Transaction tx(db_);
  db_.prepare("INSERT INTO measurements (campaign_id, test, data_json, created_at) VALUES (:c, :t, :d, :now)")
      .bind(":c", campaign_id).bind(":t", test).bind(":d", data_json).bind(":now", now_s()).run();
  db_.prepare("INSERT INTO events (campaign_id, at, kind, message) VALUES (:c, :now, 'measurement', :m)")
      .bind(":c", campaign_id).bind(":now", now_s()).bind(":m", "measured " + test + " data received").run();
  tx.commit();
}

std::vector<std::pair<std::string, std::string>> CampaignStore::measurements(std::int64_t campaign_id) {
  auto s = db_.prepare("SELECT test, data_json FROM measurements m WHERE campaign_id = :c AND id = "
                       "(SELECT max(id) FROM measurements WHERE campaign_id = m.campaign_id AND test = m.test) ORDER BY test");
  s.bind(":c", campaign_id);
  std::vector<std::pair<std::string, std::string>> out;
  while (s.step()) out.emplace_back(s.column_text(0), s.column_text(1));
  return out;
}

void CampaignStore::save_solutions(std::int64_t campaign_id, const std::vector<std::string>& solution_json) {
  Transaction tx(db_);
  db_.prepare("DELETE FROM solutions WHERE campaign_id = :c").bind(":c", campaign_id).run();
  auto ins = db_.prepare("INSERT INTO solutions (campaign_id, rank, solution_json) VALUES (:c, :r, :j)");
  for (std::size_t i = 0; i < solution_json.size(); ++i)
    ins.bind(":c", campaign_id).bind(":r", static_cast<std::int64_t>(i + 1)).bind(":j", solution_json[i]).run();
  tx.commit();
}

std::vector<std::string> CampaignStore::solutions(std::int64_t campaign_id) {
  auto s = db_.prepare("SELECT solution_json FROM solutions WHERE campaign_id = :c ORDER BY rank");
  s.bind(":c", campaign_id);
  std::vector<std::string> out;
  while (s.step()) out.push_back(s.column_text(0));
  return out;
}

std::vector<RunRecord> CampaignStore::queued_runs(int limit) {
  auto s = db_.prepare(std::string(kRunColumns) +
                       "JOIN campaigns c ON c.id = r.campaign_id WHERE r.status = 'queued' AND c.state = 'running' "
                       "ORDER BY r.campaign_id, r.id LIMIT :n");
  s.bind(":n", std::int64_t{limit});
  return read_runs(s);
}

std::vector<RunRecord> CampaignStore::runs_of_stage(std::int64_t stage_id) {
  auto s = db_.prepare(std::string(kRunColumns) + "WHERE p.stage_id = :s ORDER BY p.idx, r.replicate");
  s.bind(":s", stage_id);
  return read_runs(s);
}

std::vector<RunRecord> CampaignStore::runs_of_campaign(std::int64_t campaign_id) {
  auto s = db_.prepare(std::string(kRunColumns) + "WHERE r.campaign_id = :c ORDER BY s.ordinal, p.idx, r.replicate");
  s.bind(":c", campaign_id);
  return read_runs(s);
}

std::optional<RunRecord> CampaignStore::run(std::int64_t run_id) {
  auto s = db_.prepare(std::string(kRunColumns) + "WHERE r.id = :id");
  s.bind(":id", run_id);
  if (!s.step()) return std::nullopt;
  return read_run(s);
}

bool CampaignStore::start_run(std::int64_t run_id) {
  db_.prepare("UPDATE runs SET status = 'running', attempts = attempts + 1, started_at = :now, progress = 0, "
              "phase = 'starting' WHERE id = :id AND status = 'queued'")
      .bind(":now", now_s()).bind(":id", run_id).run();
  return db_.changes() == 1;
}

std::optional<RunRecord> CampaignStore::identical_run(const RunRecord& run) {
  if (run.test_json == "{}") return std::nullopt;
  auto q = db_.prepare(std::string(kRunColumns) +
                       "WHERE p.params_json = :params AND p.test_json = :test AND r.seed = :seed AND r.id != :id "
                       "AND r.status IN ('done','running') ORDER BY r.status = 'done' DESC, r.id LIMIT 1");
  q.bind(":params", run.params_json).bind(":test", run.test_json).bind(":seed", run.seed).bind(":id", run.id);
  if (!q.step()) return std::nullopt;
  return read_run(q);
}

bool CampaignStore::finish_run(std::int64_t run_id, double response, const std::string& result_json, double wall_s) {
  db_.prepare("UPDATE runs SET status = 'done', response = :y, result_json = :r, wall_s = :w, finished_at = :now, "
              "progress = 1, phase = 'done', error = NULL WHERE id = :id AND status = 'running'")
      .bind(":y", response).bind(":r", result_json).bind(":w", wall_s).bind(":now", now_s()).bind(":id", run_id).run();
  return db_.changes() == 1;
}

std::string CampaignStore::fail_run(std::int64_t run_id, const std::string& error, std::int64_t new_seed,
                                    int max_retries) {
  Transaction tx(db_);
  auto q = db_.prepare("SELECT attempts, campaign_id FROM runs WHERE id = :id AND status = 'running'");
  q.bind(":id", run_id);
  if (!q.step()) return "unchanged";
  const int attempts = static_cast<int>(q.column_int(0));
  const std::int64_t campaign_id = q.column_int(1);
  const bool retry = attempts <= max_retries;
  if (retry)
    db_.prepare("UPDATE runs SET status = 'queued', seed = :seed, error = :e, progress = 0, phase = NULL WHERE id = :id")
        .bind(":seed", new_seed).bind(":e", error).bind(":id", run_id).run();
  else
    db_.prepare("UPDATE runs SET status = 'failed', error = :e, finished_at = :now, phase = NULL WHERE id = :id")
        .bind(":e", error).bind(":now", now_s()).bind(":id", run_id).run();
  db_.prepare("INSERT INTO events (campaign_id, at, kind, message) VALUES (:c, :now, 'run_failed', :m)")
      .bind(":c", campaign_id).bind(":now", now_s())
      .bind(":m", "run " + std::to_string(run_id) + " attempt " + std::to_string(attempts) + " failed: " + error +
                      (retry ? " (retrying with seed " + std::to_string(new_seed) + ")" : " (giving up)"))
      .run();
  tx.commit();
  return retry ? "queued" : "failed";
}

void CampaignStore::set_progress(std::int64_t run_id, double fraction, const std::string& phase) {
  db_.prepare("UPDATE runs SET progress = :f, phase = :p WHERE id = :id AND status = 'running'")
      .bind(":f", fraction).bind(":p", phase).bind(":id", run_id).run();
}

int CampaignStore::requeue_in_flight() {
  Transaction tx(db_);
  auto per_campaign = db_.prepare("SELECT campaign_id, count(*) FROM runs WHERE status = 'running' GROUP BY campaign_id");
  std::vector<std::pair<std::int64_t, std::int64_t>> counts;
  while (per_campaign.step()) counts.emplace_back(per_campaign.column_int(0), per_campaign.column_int(1));
  db_.prepare("UPDATE runs SET status = 'queued', progress = 0, phase = NULL WHERE status = 'running'").run();
  const int n = db_.changes();
  auto event = db_.prepare("INSERT INTO events (campaign_id, at, kind, message) VALUES (:c, :now, 'restart', :m)");
  for (const auto& [campaign, count] : counts)
    event.bind(":c", campaign).bind(":now", now_s())
        .bind(":m", std::to_string(count) + " runs in flight at the last stop re-queued after a restart").run();
  tx.commit();
  return n;
}

int CampaignStore::cancel_runs(std::int64_t campaign_id) {
  db_.prepare("UPDATE runs SET status = 'cancelled', finished_at = :now "
              "WHERE campaign_id = :c AND status IN ('queued', 'running')")
      .bind(":now", now_s()).bind(":c", campaign_id).run();
  return db_.changes();
}

RunCounts CampaignStore::run_counts(std::int64_t campaign_id, std::optional<std::int64_t> stage_id) {
  auto s = db_.prepare(stage_id ? "SELECT r.status, count(*) FROM runs r JOIN points p ON p.id = r.point_id "
                                  "WHERE r.campaign_id = :c AND p.stage_id = :s GROUP BY r.status"
                                : "SELECT status, count(*) FROM runs WHERE campaign_id = :c GROUP BY status");
  s.bind(":c", campaign_id);
  if (stage_id) s.bind(":s", *stage_id);
  RunCounts c;
  while (s.step()) {
    const std::string st = s.column_text(0);
    const int n = static_cast<int>(s.column_int(1));
    if (st == "queued") c.queued = n;
    else if (st == "running") c.running = n;
    else if (st == "done") c.done = n;
    else if (st == "failed") c.failed = n;
    else if (st == "cancelled") c.cancelled = n;
  }
  return c;
}

std::optional<double> CampaignStore::mean_run_wall_s(std::int64_t campaign_id) {
  auto s = db_.prepare("SELECT avg(wall_s) FROM runs WHERE campaign_id = :c AND status = 'done'");
  s.bind(":c", campaign_id);
  s.step();
  return real_or_null(s, 0);
}

}  // namespace soilcal::store
