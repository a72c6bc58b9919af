#pragma once
/// A stage's runs as one CSV table, for Design-Expert (or a spreadsheet) and for
/// `soilcal doe analyze`, which reproduces the stage's stored ANOVA from it (docs/STAGE_CSV.md).
///
/// One row per run, in stored order:
///   run_id,point,replicate,seed,status[,point_type],<coded>...,<SYMBOL: parameter>...,<response>...
/// - coded: every key of the runs' coded points; a factor by its symbol in coded units (what the
///   stage's fit uses), other keys (validation stages: level, normal_stress_kPa, ...) as stored;
/// - "A: poisson_ratio": the same factor in natural units, the value the run simulated;
/// - the response by rig: aor_deg, peak_shear_kPa (a stage with both rigs has both columns, each
///   filled on its own runs); empty unless the run is done.
/// Numbers are written in their shortest form that reads back to the same double.

#include <string>
#include <vector>

#include "service/campaign/campaign_spec.hpp"
#include "store/campaign_store.hpp"

namespace soilcal::service {

std::string stage_csv(const CampaignSpec& spec, const store::StageRecord& stage,
                      const std::vector<store::RunRecord>& runs);

/// The `soilcal doe analyze` options that reproduce the stage's stored ANOVA from its CSV
/// (pb: the main-effects fit of the factorial runs; bb: the full quadratic), or "" for a stage
/// whose analysis is not an ANOVA.
std::string stage_csv_analyze_options(const CampaignSpec& spec, const std::string& stage_name);

}  // namespace soilcal::service
