#pragma once
/// The campaign state machine: starts queued campaigns, hands queued runs to the executor,
/// records their results, and when a stage's runs are all finished analyses it and plans the
/// next stage from the stage table (stage_registry.hpp). All state is in SQLite, so after a
/// crash a new orchestrator continues where the old one stopped: in-flight runs are queued again,
/// finished runs are never run twice.

#include <atomic>
#include <condition_variable>
#include <map>
#include <mutex>
#include <string>
#include <thread>

#include "service/campaign/measurements.hpp"
#include "service/exec/executor.hpp"
#include "service/pipeline/stage_plan.hpp"
#include "store/campaign_store.hpp"
#include "store/states.hpp"

namespace soilcal::service {

class Orchestrator {
 public:
  /// Opens its own connection to `db_path` (one connection per thread). `executors` by name
  /// ("local", "slurm"): each campaign's spec says which one runs its points.
  Orchestrator(const std::string& db_path, std::map<std::string, Executor*> executors);
  Orchestrator(const std::string& db_path, Executor& local) : Orchestrator(db_path, {{"local", &local}}) {}
  ~Orchestrator();

  void start();  ///< runs the loop in a background thread
  void stop();
  void wake();  ///< something changed (a new campaign, a cancel): look now
  /// One pass of the loop (public for tests that drive it by hand).
  void tick();

 private:
  void start_queued_campaigns();
  void dispatch();
  void collect();
  void advance(const store::CampaignRecord& campaign);
  Measurements campaign_measurements(std::int64_t campaign_id, const CampaignSpec& spec);
  /// Analyses `last` when its runs are all over; false when it is not (yet) done.
  bool analyse_finished(const store::CampaignRecord& campaign, const CampaignSpec& spec,
                        const std::vector<store::StageRecord>& stages, store::StageRecord& last);
  void create(const store::CampaignRecord& campaign, const StagePlan& plan);
  void finish(const store::CampaignRecord& campaign, store::CampaignState state, const nlohmann::json& result,
              const std::optional<std::string>& error);
  void finish_done(const store::CampaignRecord& campaign, const CampaignSpec& spec);

  store::Database db_;
  store::CampaignStore store_;
  std::map<std::string, Executor*> executors_;
  struct InFlight {
    std::int64_t campaign_id;
    Executor* executor;
  };
  std::map<std::int64_t, InFlight> in_flight_;  // by run id
  std::mutex mutex_;
  std::condition_variable wake_;
  bool woken_ = false;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

}  // namespace soilcal::service
