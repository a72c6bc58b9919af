#pragma once
/// The kinds of stage a campaign runs, and their stored names: the one place the names
/// ("pb", "verify_2", ...) are spelled (the SQL `stages.name` column and the API's URLs hold them).

#include <optional>
#include <string>
#include <string_view>

namespace soilcal::service {

enum class StageKind {
  pilot,       ///< pilot: the centre point with replicate seeds, its seed sd sizes the screening
  screening,   ///< pb, pb_2, ...: Plackett-Burman screening (Liu et al. 2023, Sec. 2.6, Table 2), more replicates each
               ///< round
  path,        ///< sa: steepest ascent/descent toward the target (Table 3)
  path_check,  ///< sa_check: the path's best step and its neighbours on fresh seeds
  surface,     ///< bb: Box-Behnken, quadratic fit, ANOVA, solve (Tables 4-5)
  verification,      ///< verify, verify_2, ...: replicate runs of one solution (Sec. 3.3)
  shear_validation,  ///< ds: the calibrated set on the direct shear test (Sec. 3.4)
  effects,           ///< effects, effects_2, ...: each candidate's signature (more seeds each time), the evidence
  recalibration,     ///< recal: the chosen effect's value fitted to both tests
  confirmation,      ///< confirm: the recalibrated set on fresh runs of both tests
  tillage,           ///< tillage, tillage_2, ...: the calibrated soil in the subsoiler bin (on request)
};

/// One stage of a campaign: its kind and, for verification, which solution (1-based) it tries
/// (for effects: which round of seeds; for tillage: which request, 1-based).
struct StageId {
  StageKind kind = StageKind::screening;
  int attempt = 1;
  bool operator==(const StageId&) const = default;
};

/// The stored name: "pb", "pb_2", "sa", "bb", "verify", "verify_2", "ds", "effects", "effects_2", "recal",
/// "confirm", "tillage", "tillage_2".
std::string stage_name(StageId id);
inline std::string stage_name(StageKind kind) { return stage_name(StageId{kind, 1}); }
/// The inverse of stage_name; nullopt for a name no stage has.
std::optional<StageId> parse_stage_name(std::string_view name);

/// The state progress reports for a stage not created yet (never stored).
std::string planned_stage_state();

/// The key the replicate seeds of a stage are hashed with (run_seed): the stage name, and for
/// the AoR runs of the validation stages their own key, so they do not share seeds with shear.
std::string seed_key(StageId id);
std::string validation_aor_seed_key();

}  // namespace soilcal::service
