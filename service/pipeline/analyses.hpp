#pragma once
/// What each stage hands the next: its design and its analysis as types. Stored as JSON (the
/// conversions are in service/json/analysis_json.hpp); a later stage reads these, never raw JSON,
/// so a renamed field fails to compile rather than at run time.
///
/// Parameter sets stay JSON objects (name -> value, paper_tables.json names): they are the
/// engine's input and the API's output. Tables shown only on the page (the regression's
/// coefficient and ANOVA tables, the term diagnosis) stay as the JSON doe_json.hpp makes.

#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "doe/agreement.hpp"
#include "doe/effect_attribution.hpp"
#include "doe/effect_evidence.hpp"
#include "doe/residual_check.hpp"
#include "doe/shear_envelope.hpp"

namespace soilcal::service {

using ParameterSet = nlohmann::json;
using FactorValues = std::map<std::string, double>;  ///< symbol (or parameter) -> value

/// Mean, sample sd, count and the values of replicate responses.
struct SampleStats {
  double mean = 0, sd = 0;
  int n = 0;
  std::vector<double> values;  ///< empty when only the summary is known (a target from the spec)
};
SampleStats sample_stats(const std::vector<double>& values);

// ---- pilot ----
/// The screening's replicates sized by power from the pilot's seed sd (doe/power.hpp).
struct ScreeningSizing {
  double sigma_deg = 0;   ///< the seed sd it is sized for
  double wanted_deg = 0;  ///< plan.pb.detectable_deg
  double alpha = 0.05, power = 0.8;
  int replicates = 1;                  ///< of every screening run
  int runs = 0;                        ///< of the screening stage (factorial and centre points, replicated)
  bool capped = false;                 ///< plan.max_runs stopped it short of the power
  double detectable_deg = 0;           ///< the smallest effect detected with `power` at these replicates
  std::optional<std::string> warning;  ///< the detectable effect exceeds the physical test's sd
};
struct PilotAnalysis {
  SampleStats response;  ///< the centre point's replicates
  ScreeningSizing sizing;
};

// ---- pb ----
struct ScreeningEffect {
  std::string symbol, parameter;
  double effect = 0;  ///< high minus low (2 x the coded coefficient)
  double t = 0;
  std::optional<double> p;  ///< none when the fit has no residual degrees of freedom
  bool significant = false;
};
struct Curvature {
  double center_mean = 0, factorial_mean = 0, difference = 0;
};
struct ScreeningAnalysis {
  nlohmann::json regression;             ///< coefficients and ANOVA (analysis_to_json), for the page
  double residual_sd = 0;                ///< the regression's std_dev
  int runs = 0;                          ///< factorial runs fitted
  std::vector<ScreeningEffect> effects;  ///< most significant first
  std::vector<std::string> selected;     ///< symbols that go forward
  int significant_count = 0;
  std::optional<std::string> note;
  std::optional<Curvature> curvature;
  /// What the effects are tested against (doe/error_term.hpp): the residual, or the pure error
  /// when the main-effects model lacks fit.
  std::string error_term = "residual";
  double error_sd = 0;
  int error_df = 0;
  std::optional<double> lack_of_fit_p;
  int replicates = 1;  ///< of every factorial point
  /// Runs whose column stood (core::AorResult::column_stands): their angle is the column's wall,
  /// so the response saturates there and its scatter swells the error term.
  int standing_columns = 0;
  /// The smallest main effect this screening detects with 80 % power at its alpha, from its
  /// error term (none without error degrees of freedom).
  std::optional<double> detectable_effect_deg;
};

// ---- sa ----
struct PathPoint {
  int step = 0;
  FactorValues coded, natural;  ///< by factor symbol
  double predicted = 0;
  bool clipped = false;
};
struct PathDesign {
  std::string direction;  ///< ascent or descent
  FactorValues gradient_coded;
  std::optional<int> target_step;
  std::vector<PathPoint> points;
  std::vector<std::string> moving;  ///< the screened symbols that move along the path
  double target = 0;
};
struct PathStepResult {
  int step = 0;
  SampleStats response;
  double relative_error_percent = 0;
  double predicted = 0;
  FactorValues natural;
};
struct PathAnalysis {
  std::vector<PathStepResult> steps;
  int best_step = 0;
  double best_relative_error_percent = 0;
  double target = 0;
};

// ---- sa_check ----
/// The path's best step and its neighbours re-run on fresh seeds before the Box-Behnken design
/// is centred: the best of several noisy runs is optimistically biased (lanl/PyBNF PR #675).
struct PathCheckDesign {
  int path_best_step = 0;
  std::vector<int> steps;  ///< path point indices, in plan order
};
struct PathCheckAnalysis {
  std::vector<PathStepResult> steps;  ///< fresh seeds only
  int path_best_step = 0;
  int chosen_step = 0;  ///< closest to the target on the fresh seeds: the Box-Behnken centre
  std::optional<int> runner_up;
  /// How much farther from the target the runner-up is than the chosen step, and that
  /// difference's standard error (sqrt(s1^2/n1 + s2^2/n2)).
  double margin_deg = 0, margin_se_deg = 0;
  bool determined = false;  ///< margin > 2 SE (or no runner-up): the fresh runs make the choice
};

// ---- bb ----
struct FactorRange {
  std::string symbol;
  double low = 0, high = 0;  ///< natural units of the design's -1 and +1
};
/// Seed scatter pooled over the stages before the surface: each replicated point's sd with its
/// n - 1 degrees of freedom (pooled_seed_noise).
struct SeedNoise {
  double sd_deg = 0;
  int df = 0;
  std::vector<std::string> sources;  ///< the stages pooled
};
/// The surface's replicates (issue 14): enough that its mean prediction at every run of the design
/// has a standard error of at most plan.bb.prediction_se_deg at the pooled seed sd, capped by
/// plan.max_runs. A fit that predicts the target to +- 2 deg from one replicate of 17 runs makes
/// its solutions where it reads high: the verifications then fall short.
struct SurfaceSizing {
  SeedNoise noise;
  double wanted_se_deg = 0;    ///< plan.bb.prediction_se_deg
  double variance_factor = 0;  ///< largest x' (X'X)^-1 x over the design's runs, one replicate
  int replicates = 1;
  bool capped = false;  ///< plan.max_runs stopped it short of wanted_se_deg
  double se_deg = 0;    ///< noise.sd_deg sqrt(variance_factor / replicates)
};
struct SurfaceDesign {
  nlohmann::json layout;                          ///< design_to_json: kind, runs (for the page)
  std::vector<FactorRange> factors;               ///< the moving factors' levels
  std::map<std::string, std::string> parameters;  ///< symbol -> parameter name
  FactorValues held;                              ///< parameter -> value of the factors held
  int path_best_step = 0;
  int replicates = 1;                   ///< of every run
  std::optional<SurfaceSizing> sizing;  ///< none: plan.bb.replicates (no pilot, or no wanted SE)
};
struct TargetSolution {
  FactorValues coded;   ///< by symbol
  FactorValues values;  ///< by parameter name, natural units
  double predicted = 0, pi_low = 0, pi_high = 0, distance_to_center = 0;
  /// Standard error of the fit's mean prediction there (absent in analyses stored before it)
  std::optional<double> prediction_se_deg;
  ParameterSet parameters;  ///< the complete set
};
/// A response the surface is fitted on: one finished run, or a verification's mean counted as its
/// `replicates` runs (the least-squares coefficients are the same as with the runs themselves).
struct SurfaceObservation {
  FactorValues coded;  ///< by symbol
  double response = 0;
  int replicates = 1;
};
struct SurfaceAnalysis {
  nlohmann::json regression;  ///< analysis_to_json, diagnosis, predicted_vs_actual, polynomial
  double r2 = 0;
  bool target_reachable = false;
  std::array<double, 2> predicted_range{0, 0};
  std::vector<TargetSolution> solutions;  ///< ranked
  /// The runs it was fitted on, kept so that a failed verification can refit the surface with
  /// its own runs (refitted_solution); empty in analyses stored before they were kept.
  std::vector<SurfaceObservation> observations;
  /// The surface's own pure error (replicated runs): the noise where it was fitted, which the
  /// screening's region need not share (plan_more_surface_replicates).
  std::optional<SeedNoise> pure_error;
};

// ---- verify ----
struct VerificationDesign {
  int solution_rank = 1;
  TargetSolution solution;
};
struct VerificationAnalysis {
  SampleStats response;
  double target_mean = 0, target_sd = 0, relative_error_percent = 0;
  bool within_target_sd = false;
  double t = 0, df = 0, p = 1;
  bool passed = false;
};

// ---- ds ----
/// Why the ds stage runs a second round (ds_2): the first round's residual was significant, but
/// within doe::kRecheckMargin of its threshold, so the tests that failed run on twice the seeds
/// and the verdict is taken on all of them (doe/residual_check.hpp: the rule keeps the size).
struct ResidualRecheck {
  std::vector<std::string> tests;  ///< the failing tests given more seeds
  double margin = 0;               ///< the first round's doe::significance_margin
  doe::ResidualCheck first;        ///< the first round's residual
};
struct ShearValidationDesign {
  ParameterSet parameters;                                ///< the calibrated set
  std::vector<double> levels_kPa;                         ///< ascending normal stresses
  std::vector<doe::StrengthObservation> measured_points;  ///< every specimen
  SampleStats aor_target;                                 ///< measured AoR (or the spec's target)
  std::optional<SampleStats> aor_base;                    ///< AoR of the set from verification; none: ds runs it
  std::optional<ResidualRecheck> recheck;                 ///< ds_2: why it re-checks, and the first round
};
struct ShearValidation {
  ShearValidationDesign design;  ///< aor_base always set here
  doe::EnvelopeComparison before;
  std::vector<doe::StrengthObservation> simulated_points;
  bool significant = false;  ///< residual.significant: a measured test fails, or the joint test
  /// Every measured test (AoR and each normal stress), per test and jointly (doe/residual_check).
  doe::ResidualCheck residual;
  /// Whether each test agrees within plan.validate's tolerances (doe/agreement): validated needs it.
  doe::AgreementCheck agreement;
  std::vector<std::string> unchecked;  ///< observables left out of the check, and why
  const SampleStats& aor_base() const { return *design.aor_base; }
};

// ---- effects ----
/// Seeds per signature value of an effects stage (the ds stage's first ones), and why so many.
struct EffectSeeds {
  int seeds = 1;
  std::string reason;
};
struct EffectsDesign {
  std::vector<std::string> candidates;
  std::map<std::string, std::vector<double>> values;  ///< candidate -> signature values
  EffectSeeds seeds;
};
struct EffectsAnalysis {
  doe::EvidenceOutcome outcome = doe::EvidenceOutcome::nothing_to_add;  ///< doe::weigh_evidence
  std::vector<std::string> contenders;                                  ///< when undetermined
  /// The doe::EvidenceReport as JSON (criterion, intervals, bound flags, signature precision,
  /// separations), for the page and the API; later stages read only the typed fields.
  nlohmann::json evidence;
  /// Signatures as means over the stage's seeds (the recalibration fits them beside its own runs
  /// on the same seeds: common random numbers).
  std::map<std::string, doe::EffectSignature> signatures;
  std::vector<std::string> skipped;  ///< candidates whose signature runs did not all finish
  std::string reason;
  double base_aor_mean_deg = 0;       ///< AoR of the base set, mean over the stage's seeds
  std::optional<std::string> chosen;  ///< only when identified: it goes on to the recalibration
  std::optional<double> chosen_value;
  EffectSeeds seeds;                     ///< the seeds the evidence was weighed on (the design's)
  std::map<std::string, int> too_noisy;  ///< candidate -> seeds per value its signature needs, if too noisy
};

// ---- recal ----
struct RecalibrationDesign {
  std::string candidate, parameter;
  std::vector<double> values;
};
struct Recalibration {
  std::string candidate, parameter;
  double value = 0;
  doe::ValueInterval value_interval;  ///< the misfit's profile (stages stored before it: 0, 0)
  std::vector<double> predicted_shear_kPa;
  double predicted_aor_deg = 0, misfit = 0;
  int misfit_df = 0;
  double misfit_p = 1;  ///< chi2 tail of the misfit: small when the two tests conflict
  bool aor_within_sd = false, at_bound = false;
  std::vector<double> fit_values, fit_aor_deg;
  std::vector<std::vector<double>> fit_shear_kPa;
  /// The curves' noise: the variance of one point from its seeds (pure error) per level and for
  /// the AoR; df 0 where the curve's own residual stood in.
  std::vector<doe::PointVariance> shear_point_variance;
  doe::PointVariance aor_point_variance;
  ParameterSet parameters;  ///< the set with the effect at `value`
};

// ---- confirm ----
struct ConfirmationDesign {
  ParameterSet parameters;
};
struct Confirmation {
  doe::EnvelopeComparison after;
  std::vector<doe::StrengthObservation> simulated_points;
  SampleStats aor;
  ParameterSet parameters;
  bool aor_within_sd = false;
  doe::ResidualCheck residual;    ///< every measured test after, on seeds the recalibration never saw
  doe::AgreementCheck agreement;  ///< the same observables within plan.validate's tolerances
};

// ---- tillage ----
/// One condition of the tillage rig (core/rigs/tillage_rig.hpp): working depth and travel speed.
struct TillageCondition {
  double depth_m = 0, speed_m_s = 0;
};
/// A tillage request on the campaign's calibrated set: point i of the stage is condition i.
struct TillageDesign {
  ParameterSet parameters;  ///< the campaign result's `parameters` when the request came
  std::string preset, rolling;
  std::vector<TillageCondition> conditions;
  int replicates = 1;              ///< seeds per condition
  std::string tool;                ///< "subsoiler" (the built-in shank with a wing) or "stl"
  std::size_t tool_triangles = 0;  ///< of the tool mesh
};
/// One condition over its seeds: each seed's stationary mean force, then mean and sd over seeds.
struct TillageConditionResult {
  TillageCondition condition;
  SampleStats draft_N, vertical_N, lateral_N;
  double draft_se_N = 0;  ///< sd / sqrt(n); 0 with one seed
  double bulk_density_kg_m3 = 0;
  int failed = 0;  ///< runs of the condition that gave no result
};
/// A linear effect of a condition on the draft (least squares over every finished run).
struct TillageTrend {
  std::string factor;                                            ///< depth_m or speed_m_s
  double slope = 0, se = 0, p = 1, ci95_low = 0, ci95_high = 0;  ///< N per m, N per m/s
  bool significant = false;                                      ///< p < 0.05
};
struct TillageAnalysis {
  std::vector<TillageConditionResult> conditions;
  /// draft = b0 + b1 depth + b2 speed over the runs, for the factors the request varied; empty
  /// when the runs leave no residual degree of freedom.
  std::vector<TillageTrend> trends;
  double residual_sd_N = 0;  ///< of that fit (the seed scatter and any curvature)
  int runs_finished = 0, runs_failed = 0;
};

}  // namespace soilcal::service
