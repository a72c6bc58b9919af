#pragma once
/// A calibration campaign as the user submits it (JSON), with the paper's plan as defaults and
/// every number overridable. Parsing validates every field and reports all problems at once.

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <variant>
#include <vector>

#include "doe/choices.hpp"

namespace soilcal::service {

struct FactorSpec {
  std::string parameter;  ///< catalogue name, e.g. "soil_soil_static_friction"
  std::string symbol;     ///< short name in model terms (Table 1 letter by default)
  double low = 0, high = 0;
  bool log_scale = false;
};

struct CampaignSpec {
  std::string name = "campaign";
  std::string rig = "aor";
  std::string preset = "standard";  ///< quick (smoke test, not a calibration), standard, paper
  /// Rolling resistance of every run (core RollingChoice name): "epsd" (default: the presets'
  /// coarse graining and the resolution study were measured with it) or "type_a" (EDEM's
  /// constant directional torque, the paper's model; docs/RESOLUTION.md compares them).
  std::string rolling = "epsd";
  std::uint64_t seed = 1;
  std::vector<FactorSpec> factors;      ///< default: Liu et al. 2023, Table 1
  std::map<std::string, double> fixed;  ///< values of parameters that are not factors (default Table 6)
  struct Target {
    double mean_deg = 44.32, sd_deg = 2.001;
    int replicates = 5;  ///< physical repetitions behind mean and sd
    /// How the simulated heap's angle is read (core HeapEstimator name); the parser fills in
    /// the preset's when the body gives none.
    std::string aor_estimator;
  } target;
  /// The pilot before the screening: the centre point with `replicates` seeds; its seed sd sizes
  /// the screening's replicates (then plan.pb.replicates is not used). 0: no pilot (the
  /// default on the quick preset).
  struct Pilot {
    int replicates = 5;
  } pilot;
  struct Screening {
    int runs = 12, center_points = 1, replicates = 1, max_factors = 3;
    double alpha = 0.05;
    double detectable_deg = 2.0;  ///< the effect the pilot sizes the screening to detect (80 % power)
  } pb;
  int max_runs = 400;  ///< cap of the screening's runs when the pilot sizes it
  struct Path {
    int steps = 5, replicates = 3;
    /// Fresh seeds for each of the best step and its neighbours before the Box-Behnken design is
    /// centred (0: centre on the path's best run; the default on the quick preset).
    int check_replicates = 3;
    double step_coded = 0.5;
    doe::StepRule rule;  ///< "sign" (sign_only, Liu et al. 2023, Table 3; the default) or "proportional"
    Path();
  } sa;
  struct Surface {
    int center_points = 5, replicates = 1;
    /// With a pilot: the replicates are sized so that the fit's mean prediction at each run has
    /// at most this standard error (half the paper's measured AoR sd); 0: plan.bb.replicates.
    double prediction_se_deg = 1.0;
  } bb;
  struct Solve {
    doe::Preference preference;  ///< "nearest_center" (the default) or "desirability"
    int starts = 40;
    Solve();
  } solve;
  struct Verify {
    int replicates = 5, max_attempts = 2;
    double alpha = 0.05;
  } verify;
  /// Validation on the direct shear test and the trace of its residual (issue 6, Liu et al. 2023, Sec. 3.4-3.5).
  struct Validate {
    bool enabled = true;                  ///< runs when direct shear measurements exist
    int replicates = 2;                   ///< simulated specimens (seeds) per normal stress
    int aor_replicates = 3;               ///< AoR runs of the calibrated set when no verification measured it
    double alpha = 0.05;                  ///< significance of the residual
    double min_explained_fraction = 0.5;  ///< of the residual, for a candidate to be chosen
    std::vector<std::string> candidates{"bonds", "surface_energy", "sliding_friction", "rolling_friction",
                                        "shear_modulus"};
    int confirm_replicates = 2;  ///< per normal stress (and AoR: aor_replicates) after recalibration
    /// Seeds of each candidate's signature runs, the ds stage's first ones (common random numbers);
    /// >= 2 gives the seed-paired SE of each change (docs/EVIDENCE.md, Sec. 4).
    int effect_seeds = 1;
    /// Seeds per value a follow-up effects stage (effects_2, ...) may run when the evidence is
    /// undetermined and a contender's signature is too noisy; <= effect_seeds: no follow-up. 2 by
    /// default: the second seed is the one that pairs (docs/EVIDENCE.md, Sec. 5).
    int max_effect_seeds = 2;
    /// Agreement (doe/agreement.hpp): a test is validated only when its residual's interval lies
    /// within +- its tolerance; a residual that is merely not significant is undetermined.
    double aor_tolerance_deg = 3.0;  ///< 1.5x the paper's measured AoR sd (44.32 +- 2.0 deg, Sec. 3.1)
    double shear_tolerance = 0.15;   ///< fraction of the measured strength at each normal stress
    /// The direct shear rig of every validation run: "preset" (the preset's, 2 mm on quick and
    /// standard) or "fine" (1.05 mm: ~4x less seed scatter at ~10x the cost; core/rigs/presets.hpp).
    std::string shear_rig = "preset";
  } validate;
  /// A calibrated parameter set to validate directly (the AoR stages are skipped); empty: calibrate.
  std::map<std::string, double> calibrated;
  /// Measurements given with the spec (same document as POST .../measurements); null: none.
  nlohmann::json measurements;
  struct Execution {
    std::string executor = "local";
    double time_limit_s = 900;  ///< per run
    int retries = 2;            ///< per run, each with a new seed
  } execution;
};

struct FieldError {
  std::string field, problem;
};

/// Parses and validates; on failure returns every problem found, each naming its field
/// ("plan.pb.runs") and the allowed values.
std::variant<CampaignSpec, std::vector<FieldError>> parse_campaign_spec(const nlohmann::json& body);

/// The spec's names of the doe enums ("sign", "proportional"; "nearest_center", "desirability").
std::string spec_name(doe::StepRule rule);
std::string spec_name(doe::Preference preference);

/// The normalised spec with every default filled in (what is stored and shown).
nlohmann::json to_json(const CampaignSpec& spec);

/// The full parameter set for given factor values: fixed values, then Table 6 for the rest.
nlohmann::json parameter_set(const CampaignSpec& spec, const std::map<std::string, double>& factor_values);

}  // namespace soilcal::service
