#include "service/pipeline/progress.hpp"

#include <algorithm>

namespace soilcal::service {

int estimated_runs(const CampaignSpec& spec, const std::string& stage) {
  if (stage == "pb") return (spec.pb.runs + spec.pb.center_points) * spec.pb.replicates;
  if (stage == "sa") return spec.sa.steps * spec.sa.replicates;
  if (stage == "bb") {
    const int k = std::min<int>(spec.pb.max_factors, static_cast<int>(spec.factors.size()));
    const int edges = k == 2 ? 8 : k == 3 ? 12 : k == 4 ? 24 : k == 5 ? 40 : k == 6 ? 48 : 56;
    return (edges + spec.bb.center_points) * spec.bb.replicates;
  }
  // Validation stages: the measured normal stresses are counted when the spec carries them (4 otherwise).
  int levels = 4;
  if (spec.measurements.is_object() && spec.measurements.contains("direct_shear"))
    levels = static_cast<int>(spec.measurements["direct_shear"].size());
  const int candidates = static_cast<int>(spec.validate.candidates.size());
  if (stage == "ds") return levels * spec.validate.replicates + (spec.calibrated.empty() ? 0 : spec.validate.aor_replicates);
  if (stage == "effects") return (1 + 2 * candidates) * (levels + 1);
  if (stage == "recal") return 3 * (levels + 1);
  if (stage == "confirm") return levels * spec.validate.confirm_replicates + spec.validate.aor_replicates;
  return spec.verify.replicates;  // verify
}

CampaignProgress campaign_progress(const CampaignSpec& spec, const store::CampaignRecord& c, store::CampaignStore& store,
                                   int workers) {
  CampaignProgress p;
  const auto stages = store.stages(c.id);
  int created = 0, finished = 0;
  for (const auto& s : stages) {
    const store::RunCounts n = store.run_counts(c.id, s.id);
    const int done = n.done + n.failed + n.cancelled;
    created += n.total();
    finished += done;
    p.stages.push_back({{"name", s.name}, {"state", s.state}, {"runs", n.total()}, {"finished", done},
                        {"fraction", n.total() ? static_cast<double>(done) / n.total() : 1.0}});
  }
  int to_come = 0;
  // The stages still to come as far as they are known: effects, recal and confirm run only when
  // the residual is significant and explained, so they appear once the ds stage says so.
  std::vector<std::string> plan;
  if (spec.calibrated.empty()) plan = {"pb", "sa", "bb", "verify"};
  const bool shear_given = spec.measurements.is_object() && spec.measurements.contains("direct_shear");
  if (spec.validate.enabled && (shear_given || !spec.calibrated.empty())) plan.push_back("ds");
  const bool terminal = c.state == "done" || c.state == "failed" || c.state == "cancelled";
  if (!terminal)
    for (const auto& name : plan)
      if (std::none_of(stages.begin(), stages.end(), [&](const store::StageRecord& s) { return s.name.rfind(name, 0) == 0; })) {
        to_come += estimated_runs(spec, name);
        p.stages.push_back({{"name", name}, {"state", "planned"}, {"runs", estimated_runs(spec, name)}, {"finished", 0},
                            {"fraction", 0.0}});
      }
  p.runs_finished = finished;
  p.runs_planned = created + to_come;
  p.fraction = c.state == "done" ? 1.0 : p.runs_planned ? static_cast<double>(finished) / p.runs_planned : 0.0;
  if (const auto mean = store.mean_run_wall_s(c.id); mean && !terminal)
    p.eta_s = *mean * (p.runs_planned - finished) / std::max(1, workers);
  return p;
}

}  // namespace soilcal::service
