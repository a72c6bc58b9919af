#pragma once
/// Repository of campaigns and everything that belongs to one: stages, design points, runs,
/// events and solutions. Every state change is one transaction. Domain structs in and out; JSON
/// documents are stored as text and not interpreted here.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "store/database.hpp"
#include "store/states.hpp"

namespace soilcal::store {

struct CampaignRecord {
  std::int64_t id = 0;
  std::string name, spec_json, state;  ///< state: queued, running, done, failed, cancelled
  std::optional<std::string> current_stage, result_json, error;
  double created_at = 0, updated_at = 0;
};

struct StageRecord {
  std::int64_t id = 0, campaign_id = 0;
  std::string name;
  int ordinal = 0;
  std::string state;  ///< running, done, failed, cancelled
  std::string design_json, analysis_json;
  double started_at = 0;
  std::optional<double> finished_at;
};

struct RunRecord {
  std::int64_t id = 0, campaign_id = 0, point_id = 0, stage_id = 0;
  int point_index = 0, replicate = 0;
  std::int64_t seed = 0;
  std::string status;  ///< queued, running, done, failed, cancelled
  int attempts = 0;
  std::optional<double> response, wall_s, started_at, finished_at;
  std::optional<std::string> result_json, error, phase;
  double progress = 0;
  std::string coded_json, params_json;  ///< of the run's design point
  std::string stage_name;
  std::string test_json = "{}";  ///< the point's test (rig, preset, conditions); {} = the campaign's
};

/// A design point to create with its replicate runs.
struct NewPoint {
  std::string coded_json, params_json;
  std::vector<std::int64_t> replicate_seeds;
  std::string test_json = "{}";  ///< rig, preset and conditions when not the campaign's own test
};

struct EventRecord {
  std::int64_t id = 0;
  double at = 0;
  std::string kind, message;
};

struct RunCounts {
  int queued = 0, running = 0, done = 0, failed = 0, cancelled = 0;
  int total() const { return queued + running + done + failed + cancelled; }
};

/// Statements come from the connection's cache (Database::cached): a store made per request on a
/// pooled connection reuses what earlier requests on that connection prepared.
class CampaignStore {
 public:
  explicit CampaignStore(Database& db) : db_(db) {}

  std::int64_t create_campaign(const std::string& name, const std::string& spec_json);
  std::optional<CampaignRecord> campaign(std::int64_t id);
  std::vector<CampaignRecord> campaigns();
  /// Campaigns in a state, oldest first.
  std::vector<CampaignRecord> campaigns_in(const std::string& state);
  /// What a state change did: applied, or refused because the campaign is gone (from = nullopt)
  /// or the state machine (states.hpp) does not allow it from `from`.
  struct Transition {
    bool applied = false;
    std::optional<CampaignState> from;
    int runs_ended = 0;  ///< queued and running runs cancelled because the campaign ended
  };
  /// Reads the state and changes it in one transaction, or refuses (see states.hpp). Entering a
  /// terminal state ends every queued and running run of the campaign; `result_json` is stored
  /// with the change when given.
  Transition transition_campaign(std::int64_t id, CampaignState to, const std::optional<std::string>& current_stage,
                                 const std::optional<std::string>& error = std::nullopt,
                                 const std::optional<std::string>& result_json = std::nullopt);
  /// transition_campaign by state name; true if applied.
  bool set_campaign_state(std::int64_t id, const std::string& state, const std::optional<std::string>& current_stage,
                          const std::optional<std::string>& error = std::nullopt);
  void set_campaign_result(std::int64_t id, const std::string& result_json);
  /// Removes the campaign and everything that belongs to it; false if there was none.
  bool delete_campaign(std::int64_t id);

  /// Records an event; nothing if the campaign was deleted meanwhile.
  void add_event(std::int64_t campaign_id, const std::string& kind, const std::string& message);
  std::vector<EventRecord> events(std::int64_t campaign_id, int limit = 100);

  /// Creates a stage with its points and queued runs in one transaction; returns the stage id,
  /// or nullopt (and nothing created) if the campaign is not running (cancelled meanwhile).
  std::optional<std::int64_t> create_stage(std::int64_t campaign_id, const std::string& name,
                                           const std::string& design_json, const std::vector<NewPoint>& points);
  /// A finished (done) campaign runs one more stage that uses its result (the tillage rig):
  /// done -> running and the stage created in one transaction, so the orchestrator never sees
  /// the campaign running without the stage. nullopt (nothing changed) unless the campaign is done.
  std::optional<std::int64_t> reopen_with_stage(std::int64_t campaign_id, const std::string& name,
                                                const std::string& design_json, const std::vector<NewPoint>& points);
  std::vector<StageRecord> stages(std::int64_t campaign_id);
  std::optional<StageRecord> stage(std::int64_t campaign_id, const std::string& name);
  void finish_stage(std::int64_t stage_id, const std::string& state, const std::string& analysis_json);

  /// Stores a measurement document for `test` (angle_of_repose, direct_shear); the latest wins.
  void add_measurement(std::int64_t campaign_id, const std::string& test, const std::string& data_json);
  /// The latest document per test.
  std::vector<std::pair<std::string, std::string>> measurements(std::int64_t campaign_id);

  void save_solutions(std::int64_t campaign_id, const std::vector<std::string>& solution_json);
  std::vector<std::string> solutions(std::int64_t campaign_id);

  // ---- runs ----
  /// Queued runs of running campaigns, oldest campaign first, at most `limit`.
  std::vector<RunRecord> queued_runs(int limit);
  std::vector<RunRecord> runs_of_stage(std::int64_t stage_id);
  std::vector<RunRecord> runs_of_campaign(std::int64_t campaign_id);
  std::optional<RunRecord> run(std::int64_t run_id);
  /// queued -> running (attempts + 1); false if the run was not queued (cancelled meanwhile).
  bool start_run(std::int64_t run_id);
  /// running -> done; false (and no change) if the run was not running, so a result is never
  /// recorded twice.
  bool finish_run(std::int64_t run_id, double response, const std::string& result_json, double wall_s);
  /// running -> queued with `new_seed` while attempts <= max_retries, else -> failed.
  /// Returns the new status.
  std::string fail_run(std::int64_t run_id, const std::string& error, std::int64_t new_seed, int max_retries);
  /// A run with the same parameters, test and seed as `run`: of any campaign when the test is
  /// spelled out, of the same campaign when it is the campaign's own ('{}': a screening or surface
  /// round repeating the first seeds of the one before). The finished one if there is one, else
  /// a running one; nullopt if neither.
  std::optional<RunRecord> identical_run(const RunRecord& run);
  void set_progress(std::int64_t run_id, double fraction, const std::string& phase);
  /// After a restart: runs that were in flight are queued again. Returns how many.
  int requeue_in_flight();
  /// Cancels the queued and running runs of a campaign; returns how many.
  int cancel_runs(std::int64_t campaign_id);
  RunCounts run_counts(std::int64_t campaign_id, std::optional<std::int64_t> stage_id = std::nullopt);
  /// Mean wall time of finished runs of the campaign (for the ETA).
  std::optional<double> mean_run_wall_s(std::int64_t campaign_id);

 private:
  std::optional<CampaignState> campaign_state(std::int64_t campaign_id);
  /// The stage, its points and runs, and its event (inside the caller's transaction).
  std::int64_t insert_stage(std::int64_t campaign_id, const std::string& name, const std::string& design_json,
                            const std::vector<NewPoint>& points);
  /// create_stage's points and their queued runs (inside its transaction).
  void insert_points(std::int64_t campaign_id, std::int64_t stage_id, const std::vector<NewPoint>& points);
  Database& db_;
};

/// Seconds since the Unix epoch (wall clock), as stored in *_at columns.
double now_s();

}  // namespace soilcal::store
