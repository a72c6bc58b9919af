// The seed scatter a campaign has seen before its response surface: every replicated point of the
// pilot, the steepest path and its check, and the screening's error term once it is replicated,
// pooled by degrees of freedom (s^2 = sum df_i s_i^2 / sum df_i). The pilot sees the centre only;
// the path and its check see the region the surface is centred in.
#include <cmath>

#include "doe/hypothesis_tests.hpp"
#include "service/pipeline/stages.hpp"

namespace soilcal::service {
namespace {

// The pool and the stages that added to it.
struct Pool {
  doe::VariancePool variances;
  std::vector<std::string> sources;

  void add(const SampleStats& s) {
    if (s.n >= 2) add(s.sd, s.n - 1);
  }
  void add(double sd, int df_i) { variances.add(sd, df_i); }
  int df() const { return static_cast<int>(variances.df()); }
  void mark(const std::string& stage, int df_before) {
    if (df() > df_before) sources.push_back(stage);
  }
};

}  // namespace

std::optional<SeedNoise> pooled_seed_noise(const CampaignHistory& history) {
  Pool pool;
  if (const auto pilot = history.analysis_if<PilotAnalysis>(StageKind::pilot)) {
    pool.add(pilot->response);
    pool.mark(stage_name(StageKind::pilot), 0);
  }
  if (const auto pb = history.analysis_if<ScreeningAnalysis>(StageKind::screening)) {
    const int before = pool.df();
    // replicated: the pure error, or a residual whose lack of fit was not significant
    if (pb->replicates >= 2 && pb->error_df > 0) pool.add(pb->error_sd, pb->error_df);
    pool.mark(stage_name(StageKind::screening), before);
  }
  if (const auto path = history.analysis_if<PathAnalysis>(StageKind::path)) {
    const int before = pool.df();
    for (const auto& s : path->steps) pool.add(s.response);
    pool.mark(stage_name(StageKind::path), before);
  }
  if (const auto check = history.analysis_if<PathCheckAnalysis>(StageKind::path_check)) {
    const int before = pool.df();
    for (const auto& s : check->steps) pool.add(s.response);
    pool.mark(stage_name(StageKind::path_check), before);
  }
  if (pool.df() == 0) return std::nullopt;
  return SeedNoise{pool.variances.sd(), pool.df(), pool.sources};
}

}  // namespace soilcal::service
