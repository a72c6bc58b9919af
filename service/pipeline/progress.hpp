#pragma once
/// Progress and ETA of a campaign from its stored runs and the plan of the stages to come.

#include <nlohmann/json.hpp>
#include <optional>

#include "service/campaign/campaign_spec.hpp"
#include "store/campaign_store.hpp"

namespace soilcal::service {

struct CampaignProgress {
  double fraction = 0;          ///< finished runs / (created runs + runs of stages to come)
  std::optional<double> eta_s;  ///< remaining runs x mean run time / workers
  int runs_finished = 0, runs_planned = 0;
  nlohmann::json stages = nlohmann::json::array();  ///< [{name, state, fraction, runs}]
};

CampaignProgress campaign_progress(const CampaignSpec& spec, const store::CampaignRecord& campaign,
                                   store::CampaignStore& store, int workers);

}  // namespace soilcal::service
