#include "service/pipeline/progress.hpp"

#include <algorithm>

#include "service/pipeline/stage_registry.hpp"
#include "store/states.hpp"

namespace soilcal::service {

CampaignProgress campaign_progress(const CampaignSpec& spec, const store::CampaignRecord& c,
                                   store::CampaignStore& store, int workers) {
  CampaignProgress p;
  const auto stages = store.stages(c.id);
  int created = 0, finished = 0;
  for (const auto& s : stages) {
    const store::RunCounts n = store.run_counts(c.id, s.id);
    const int done = n.done + n.failed + n.cancelled;
    created += n.total();
    finished += done;
    p.stages.push_back({{"name", s.name},
                        {"state", s.state},
                        {"runs", n.total()},
                        {"finished", done},
                        {"fraction", n.total() ? static_cast<double>(done) / n.total() : 1.0}});
  }
  int to_come = 0;
  // The stages still to come as far as they are known: effects, recal and confirm run only when
  // the residual is significant and explained, so they appear once the ds stage says so.
  const bool terminal = store::is_terminal(*store::state_named<store::CampaignState>(c.state));
  if (!terminal)
    for (const auto& row : stage_table()) {
      const bool exists = std::any_of(stages.begin(), stages.end(),
                                      [&](const store::StageRecord& s) { return CampaignHistory::is(s, row.kind); });
      if (exists || !row.expected(spec)) continue;
      const int runs = row.planned_runs(spec);
      to_come += runs;
      p.stages.push_back({{"name", stage_name(row.kind)},
                          {"state", planned_stage_state()},
                          {"runs", runs},
                          {"finished", 0},
                          {"fraction", 0.0}});
    }
  p.runs_finished = finished;
  p.runs_planned = created + to_come;
  p.fraction = c.state == store::to_string(store::CampaignState::done) ? 1.0
               : p.runs_planned                                        ? static_cast<double>(finished) / p.runs_planned
                                                                       : 0.0;
  if (const auto mean = store.mean_run_wall_s(c.id); mean && !terminal)
    p.eta_s = *mean * (p.runs_planned - finished) / std::max(1, workers);
  return p;
}

}  // namespace soilcal::service
