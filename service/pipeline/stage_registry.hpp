#pragma once
/// The one table of a campaign's stages: for each kind, how its finished runs are analysed,
/// what comes after it, and how many runs it takes before it is planned. The orchestrator
/// looks a finished stage up here; adding a stage is its file (stages.hpp) and one row.

#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "service/campaign/measurements.hpp"
#include "service/pipeline/stages.hpp"

namespace soilcal::service {

/// What a stage's row sees: the campaign so far and the stage just finished (with its analysis
/// once analysed).
struct StageContext {
  const CampaignSpec& spec;
  const CampaignHistory& history;
  const store::StageRecord& stage;
  const Runs& runs;
  std::function<Measurements()> measurements;  ///< posted, or given with the spec
};

/// What follows an analysed stage.
struct NextStage {
  std::optional<StagePlan> plan;       ///< none: the campaign is done
  std::vector<std::string> solutions;  ///< ranked solutions to keep (JSON), when the stage found them
  std::optional<std::string> event;    ///< a line for the event log ("verification")
};

struct StageDefinition {
  StageKind kind;
  StageAnalysis (*analyse)(const StageContext&);
  NextStage (*next)(const StageContext&);
  /// Runs the stage will take, for progress before it is planned.
  int (*planned_runs)(const CampaignSpec&);
  /// Whether a campaign with this spec runs the stage for sure (stages that only follow a
  /// finding, like effects after a significant residual, are not shown before they exist).
  bool (*expected)(const CampaignSpec&);
};

/// In the order a campaign runs them.
const std::vector<StageDefinition>& stage_table();
const StageDefinition& stage_definition(StageKind kind);
/// The definition of a stored stage; throws std::runtime_error for a name no stage has.
const StageDefinition& stage_definition(const store::StageRecord& stage);

/// The first stage of a campaign: the screening, or the validation of a given parameter set;
/// a string says why the campaign cannot start.
std::variant<StagePlan, std::string> first_stage(const CampaignSpec& spec, const Measurements& measured);

}  // namespace soilcal::service
