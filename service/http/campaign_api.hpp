#pragma once
/// The REST handlers: parse, validate, call the store, serialise. They never run simulations:
/// a campaign is persisted and the orchestrator is woken.

#include <functional>
#include <mutex>

#include "service/http/api_types.hpp"
#include "store/campaign_store.hpp"

namespace soilcal::service {

class CampaignApi {
 public:
  /// `wake` tells the orchestrator that something changed; `workers` feeds the ETA.
  CampaignApi(const std::string& db_path, std::function<void()> wake, int workers);

  ApiResponse create_campaign(const ApiRequest&);
  ApiResponse list_campaigns(const ApiRequest&);
  ApiResponse get_campaign(const ApiRequest&);
  ApiResponse get_points(const ApiRequest&);
  ApiResponse get_stage(const ApiRequest&);
  ApiResponse get_parameters(const ApiRequest&);
  ApiResponse get_run(const ApiRequest&);
  ApiResponse get_report(const ApiRequest&);
  ApiResponse post_measurements(const ApiRequest&);
  ApiResponse get_measurements(const ApiRequest&);
  ApiResponse cancel_campaign(const ApiRequest&);
  ApiResponse delete_campaign(const ApiRequest&);
  ApiResponse health(const ApiRequest&);
  ApiResponse defaults(const ApiRequest&);

 private:
  store::CampaignRecord campaign_or_404(const ApiRequest& req);
  nlohmann::json summary(const store::CampaignRecord& c);

  std::mutex mutex_;  // one connection, shared by the server's threads
  store::Database db_;
  store::CampaignStore store_;
  std::function<void()> wake_;
  int workers_;
  double started_at_;
};

}  // namespace soilcal::service
