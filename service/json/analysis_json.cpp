#include "service/json/analysis_json.hpp"

#include <cmath>
#include <stdexcept>

#include "doe/hypothesis_tests.hpp"
#include "service/json/json_read.hpp"

namespace {
using nlohmann::json;
using soilcal::service::number_at;

template <class T>
void read(const json& j, const char* key, T& out) {
  j.at(key).get_to(out);
}

// The rest of an object once the typed keys are taken out (tables kept for the page).
json without(json j, std::initializer_list<const char*> keys) {
  for (const char* k : keys) j.erase(k);
  return j;
}

}  // namespace

namespace soilcal::doe {

void to_json(json& j, const StrengthObservation& o) { j = json::array({o.normal_stress_kPa, o.shear_kPa}); }
void from_json(const json& j, StrengthObservation& o) {
  o.normal_stress_kPa = j.at(0).get<double>();
  o.shear_kPa = j.at(1).get<double>();
}

void to_json(json& j, const MohrCoulombEstimate& m) {
  j = {{"cohesion_kPa", m.cohesion_kPa},
       {"cohesion_se_kPa", m.cohesion_se_kPa},
       {"tan_phi", m.tan_phi},
       {"tan_phi_se", m.tan_phi_se},
       {"friction_angle_deg", m.friction_angle_deg},
       {"r2", m.r2},
       {"n", m.n}};
}
void from_json(const json& j, MohrCoulombEstimate& m) {
  m.cohesion_kPa = number_at(j, "cohesion_kPa");
  m.cohesion_se_kPa = number_at(j, "cohesion_se_kPa");
  m.tan_phi = number_at(j, "tan_phi");
  m.tan_phi_se = j.contains("tan_phi_se") ? number_at(j, "tan_phi_se") : 0.0;  // not stored before
  m.friction_angle_deg = number_at(j, "friction_angle_deg");
  m.r2 = number_at(j, "r2");
  read(j, "n", m.n);
}

void to_json(json& j, const LevelResidual& l) {
  j = {{"normal_stress_kPa", l.normal_stress_kPa},
       {"measured_mean_kPa", l.measured_mean_kPa},
       {"measured_sd_kPa", l.measured_sd_kPa},
       {"measured_n", l.measured_n},
       {"simulated_mean_kPa", l.simulated_mean_kPa},
       {"simulated_sd_kPa", l.simulated_sd_kPa},
       {"simulated_n", l.simulated_n},
       {"residual_kPa", l.residual_kPa},
       {"standard_error_kPa", l.standard_error_kPa},
       {"relative_error", l.relative_error},
       {"p", l.p},
       {"significant", l.significant}};
}
void from_json(const json& j, LevelResidual& l) {
  l.normal_stress_kPa = number_at(j, "normal_stress_kPa");
  l.measured_mean_kPa = number_at(j, "measured_mean_kPa");
  l.measured_sd_kPa = number_at(j, "measured_sd_kPa");
  read(j, "measured_n", l.measured_n);
  l.simulated_mean_kPa = number_at(j, "simulated_mean_kPa");
  l.simulated_sd_kPa = number_at(j, "simulated_sd_kPa");
  read(j, "simulated_n", l.simulated_n);
  l.residual_kPa = number_at(j, "residual_kPa");
  l.standard_error_kPa = number_at(j, "standard_error_kPa");
  l.relative_error = number_at(j, "relative_error");
  l.p = number_at(j, "p");
  read(j, "significant", l.significant);
}

void to_json(json& j, const EnvelopeComparison& c) {
  j = {{"measured_envelope", c.measured},
       {"simulated_envelope", c.simulated},
       {"cohesion_offset_kPa", c.cohesion_offset_kPa},
       {"cohesion_offset_se_kPa", c.cohesion_offset_se_kPa},
       {"cohesion_offset_p", c.cohesion_offset_p},
       {"slope_offset", c.slope_offset},
       {"slope_offset_se", c.slope_offset_se},
       {"slope_offset_p", c.slope_offset_p},
       {"joint_F", c.joint_F},
       {"joint_p", c.joint_p},
       {"df_residual", c.df_residual},
       {"levels", c.levels},
       {"rmse_kPa", c.rmse_kPa},
       {"rmse_floor_kPa", c.rmse_floor_kPa},
       {"max_relative_error", c.max_relative_error},
       {"significant", c.significant},
       {"alpha", c.alpha}};
}
void from_json(const json& j, EnvelopeComparison& c) {
  read(j, "measured_envelope", c.measured);
  read(j, "simulated_envelope", c.simulated);
  c.cohesion_offset_kPa = number_at(j, "cohesion_offset_kPa");
  c.cohesion_offset_se_kPa = number_at(j, "cohesion_offset_se_kPa");
  c.cohesion_offset_p = number_at(j, "cohesion_offset_p");
  c.slope_offset = number_at(j, "slope_offset");
  c.slope_offset_se = number_at(j, "slope_offset_se");
  c.slope_offset_p = number_at(j, "slope_offset_p");
  c.joint_F = number_at(j, "joint_F");
  c.joint_p = number_at(j, "joint_p");
  read(j, "df_residual", c.df_residual);
  read(j, "levels", c.levels);
  c.rmse_kPa = number_at(j, "rmse_kPa");
  // analyses stored before the floor was reported have none (NaN, written as null)
  c.rmse_floor_kPa =
      j.contains("rmse_floor_kPa") ? number_at(j, "rmse_floor_kPa") : std::numeric_limits<double>::quiet_NaN();
  c.max_relative_error = number_at(j, "max_relative_error");
  read(j, "significant", c.significant);
  c.alpha = number_at(j, "alpha");
}

void to_json(json& j, const CandidateExplanation& k) {
  j = {{"name", k.name},
       {"parameter", k.parameter},
       {"value", k.value},
       {"base_value", k.base_value},
       {"explained_fraction", k.explained_fraction},
       {"rmse_before_kPa", k.rmse_before_kPa},
       {"rmse_after_kPa", k.rmse_after_kPa},
       {"aor_predicted_deg", k.aor_predicted_deg},
       {"aor_within_sd", k.aor_within_sd},
       {"residual_after_kPa", k.residual_after_kPa}};
}
void from_json(const json& j, CandidateExplanation& k) {
  read(j, "name", k.name);
  read(j, "parameter", k.parameter);
  k.value = number_at(j, "value");
  k.base_value = number_at(j, "base_value");
  k.explained_fraction = number_at(j, "explained_fraction");
  k.rmse_before_kPa = number_at(j, "rmse_before_kPa");
  k.rmse_after_kPa = number_at(j, "rmse_after_kPa");
  k.aor_predicted_deg = number_at(j, "aor_predicted_deg");
  read(j, "aor_within_sd", k.aor_within_sd);
  read(j, "residual_after_kPa", k.residual_after_kPa);
}

}  // namespace soilcal::doe

namespace soilcal::service {

// ---- shared ----

void to_json(json& j, const SampleStats& s) {
  j = {{"mean", s.mean}, {"sd", s.sd}, {"n", s.n}};
  if (!s.values.empty()) j["values"] = s.values;
}
void from_json(const json& j, SampleStats& s) {
  s.mean = number_at(j, "mean");
  s.sd = number_at(j, "sd");
  read(j, "n", s.n);
  s.values = j.value("values", std::vector<double>{});
}

// ---- pilot ----

void to_json(json& j, const ScreeningSizing& z) {
  j = {{"sigma_deg", z.sigma_deg},
       {"wanted_deg", z.wanted_deg},
       {"alpha", z.alpha},
       {"power", z.power},
       {"replicates", z.replicates},
       {"runs", z.runs},
       {"capped", z.capped},
       {"detectable_deg", z.detectable_deg},
       {"warning", z.warning ? json(*z.warning) : json(nullptr)}};
}
void from_json(const json& j, ScreeningSizing& z) {
  z.sigma_deg = number_at(j, "sigma_deg");
  z.wanted_deg = number_at(j, "wanted_deg");
  z.alpha = number_at(j, "alpha");
  z.power = number_at(j, "power");
  read(j, "replicates", z.replicates);
  read(j, "runs", z.runs);
  read(j, "capped", z.capped);
  z.detectable_deg = number_at(j, "detectable_deg");
  z.warning = j.at("warning").is_null() ? std::nullopt : std::optional<std::string>(j.at("warning").get<std::string>());
}

void to_json(json& j, const PilotAnalysis& a) {
  j = {{"response", a.response}, {"sizing", a.sizing}, {"sd_interval_95_deg", nullptr}};
  // how well n seeds know the sd the screening is sized on
  if (a.response.n >= 2) {
    const doe::SdInterval ci = doe::sd_confidence_interval(a.response.sd, a.response.n);
    j["sd_interval_95_deg"] = {ci.low, ci.high};
  }
}
void from_json(const json& j, PilotAnalysis& a) {
  read(j, "response", a.response);
  read(j, "sizing", a.sizing);
}

// ---- pb ----

void to_json(json& j, const ScreeningEffect& e) {
  j = {{"symbol", e.symbol},
       {"parameter", e.parameter},
       {"effect", e.effect},
       {"t", e.t},
       {"p", e.p ? json(*e.p) : json(nullptr)},
       {"significant", e.significant}};
}
void from_json(const json& j, ScreeningEffect& e) {
  read(j, "symbol", e.symbol);
  read(j, "parameter", e.parameter);
  e.effect = number_at(j, "effect");
  e.t = number_at(j, "t");
  e.p = j.at("p").is_null() ? std::nullopt : std::optional<double>(j.at("p").get<double>());
  read(j, "significant", e.significant);
}

void to_json(json& j, const Curvature& c) {
  j = {{"center_mean", c.center_mean}, {"factorial_mean", c.factorial_mean}, {"difference", c.difference}};
}
void from_json(const json& j, Curvature& c) {
  c.center_mean = number_at(j, "center_mean");
  c.factorial_mean = number_at(j, "factorial_mean");
  c.difference = number_at(j, "difference");
}

void to_json(json& j, const ScreeningAnalysis& a) {
  j = a.regression;
  j["effects"] = a.effects;
  j["selected"] = a.selected;
  j["significant_count"] = a.significant_count;
  if (a.note) j["note"] = *a.note;
  if (a.curvature) j["curvature"] = *a.curvature;
  if (a.detectable_effect_deg) j["detectable_effect_deg"] = *a.detectable_effect_deg;
  j["error_term"] = {{"source", a.error_term},
                     {"sd", a.error_sd},
                     {"df", a.error_df},
                     {"lack_of_fit_p", a.lack_of_fit_p ? json(*a.lack_of_fit_p) : json(nullptr)}};
  j["replicates"] = a.replicates;
  j["standing_columns"] = a.standing_columns;
}
void from_json(const json& j, ScreeningAnalysis& a) {
  a.regression = without(j, {"effects", "selected", "significant_count", "note", "curvature", "detectable_effect_deg",
                             "error_term", "replicates", "standing_columns"});
  a.residual_sd = number_at(j, "std_dev");
  read(j, "runs", a.runs);
  read(j, "effects", a.effects);
  read(j, "selected", a.selected);
  read(j, "significant_count", a.significant_count);
  a.note = j.contains("note") ? std::optional<std::string>(j.at("note").get<std::string>()) : std::nullopt;
  a.curvature = j.contains("curvature") ? std::optional<Curvature>(j.at("curvature").get<Curvature>()) : std::nullopt;
  // Analyses stored before the error term was chosen tested against the residual.
  a.error_term = "residual";
  a.error_sd = a.residual_sd;
  a.error_df = j.contains("residual") && j.at("residual").is_object() ? j.at("residual").value("df", 0) : 0;
  if (j.contains("error_term")) {
    const json& e = j.at("error_term");
    read(e, "source", a.error_term);
    a.error_sd = number_at(e, "sd");
    read(e, "df", a.error_df);
    a.lack_of_fit_p =
        e.at("lack_of_fit_p").is_null() ? std::nullopt : std::optional<double>(e.at("lack_of_fit_p").get<double>());
  }
  if (j.contains("replicates")) read(j, "replicates", a.replicates);
  if (j.contains("standing_columns")) read(j, "standing_columns", a.standing_columns);
  a.detectable_effect_deg = j.contains("detectable_effect_deg") && !j.at("detectable_effect_deg").is_null()
                                ? std::optional<double>(j.at("detectable_effect_deg").get<double>())
                                : std::nullopt;
}

// ---- sa ----

void to_json(json& j, const PathPoint& p) {
  j = {
      {"step", p.step}, {"coded", p.coded}, {"natural", p.natural}, {"predicted", p.predicted}, {"clipped", p.clipped}};
}
void from_json(const json& j, PathPoint& p) {
  read(j, "step", p.step);
  read(j, "coded", p.coded);
  read(j, "natural", p.natural);
  p.predicted = number_at(j, "predicted");
  read(j, "clipped", p.clipped);
}

void to_json(json& j, const PathDesign& d) {
  j = {{"direction", d.direction},
       {"gradient_coded", d.gradient_coded},
       {"target_step", d.target_step ? json(*d.target_step) : json(nullptr)},
       {"points", d.points},
       {"moving", d.moving},
       {"target", d.target}};
}
void from_json(const json& j, PathDesign& d) {
  read(j, "direction", d.direction);
  read(j, "gradient_coded", d.gradient_coded);
  d.target_step = j.at("target_step").is_null() ? std::nullopt : std::optional<int>(j.at("target_step").get<int>());
  read(j, "points", d.points);
  read(j, "moving", d.moving);
  d.target = number_at(j, "target");
}

void to_json(json& j, const PathStepResult& s) {
  j = {{"step", s.step},
       {"mean", s.response.mean},
       {"sd", s.response.sd},
       {"n", s.response.n},
       {"relative_error_percent", s.relative_error_percent},
       {"predicted", s.predicted},
       {"natural", s.natural}};
}
void from_json(const json& j, PathStepResult& s) {
  read(j, "step", s.step);
  s.response = j.get<SampleStats>();
  s.relative_error_percent = number_at(j, "relative_error_percent");
  s.predicted = number_at(j, "predicted");
  read(j, "natural", s.natural);
}

void to_json(json& j, const PathAnalysis& a) {
  j = {{"steps", a.steps},
       {"best_step", a.best_step},
       {"best_relative_error_percent", a.best_relative_error_percent},
       {"target", a.target}};
}
void from_json(const json& j, PathAnalysis& a) {
  read(j, "steps", a.steps);
  read(j, "best_step", a.best_step);
  a.best_relative_error_percent = number_at(j, "best_relative_error_percent");
  a.target = number_at(j, "target");
}

// ---- sa_check ----

void to_json(json& j, const PathCheckDesign& d) { j = {{"path_best_step", d.path_best_step}, {"steps", d.steps}}; }
void from_json(const json& j, PathCheckDesign& d) {
  read(j, "path_best_step", d.path_best_step);
  read(j, "steps", d.steps);
}

void to_json(json& j, const PathCheckAnalysis& a) {
  j = {{"steps", a.steps},
       {"path_best_step", a.path_best_step},
       {"chosen_step", a.chosen_step},
       {"runner_up", a.runner_up ? json(*a.runner_up) : json(nullptr)},
       {"margin_deg", a.margin_deg},
       {"margin_se_deg", a.margin_se_deg},
       {"determined", a.determined}};
}
void from_json(const json& j, PathCheckAnalysis& a) {
  read(j, "steps", a.steps);
  read(j, "path_best_step", a.path_best_step);
  read(j, "chosen_step", a.chosen_step);
  a.runner_up = j.at("runner_up").is_null() ? std::nullopt : std::optional<int>(j.at("runner_up").get<int>());
  a.margin_deg = number_at(j, "margin_deg");
  a.margin_se_deg = number_at(j, "margin_se_deg");
  read(j, "determined", a.determined);
}

// ---- bb ----

void to_json(json& j, const SeedNoise& n) { j = {{"sd_deg", n.sd_deg}, {"df", n.df}, {"sources", n.sources}}; }
void from_json(const json& j, SeedNoise& n) {
  n.sd_deg = number_at(j, "sd_deg");
  read(j, "df", n.df);
  read(j, "sources", n.sources);
}

void to_json(json& j, const SurfaceSizing& z) {
  j = {{"noise", z.noise},
       {"wanted_se_deg", z.wanted_se_deg},
       {"variance_factor", z.variance_factor},
       {"replicates", z.replicates},
       {"capped", z.capped},
       {"se_deg", z.se_deg}};
}
void from_json(const json& j, SurfaceSizing& z) {
  read(j, "noise", z.noise);
  z.wanted_se_deg = number_at(j, "wanted_se_deg");
  z.variance_factor = number_at(j, "variance_factor");
  read(j, "replicates", z.replicates);
  read(j, "capped", z.capped);
  z.se_deg = number_at(j, "se_deg");
}

void to_json(json& j, const SurfaceDesign& d) {
  j = d.layout;
  json factors = json::array();
  for (const auto& f : d.factors)
    factors.push_back({{"name", f.symbol}, {"low", f.low}, {"high", f.high}, {"unit", ""}, {"log_scale", false}});
  j["factors"] = factors;
  j["parameters"] = d.parameters;
  j["held"] = d.held;
  j["path_best_step"] = d.path_best_step;
  j["replicates"] = d.replicates;
  j["sizing"] = d.sizing ? json(*d.sizing) : json(nullptr);
}
void from_json(const json& j, SurfaceDesign& d) {
  d.layout = without(j, {"factors", "parameters", "held", "path_best_step", "replicates", "sizing"});
  d.factors.clear();
  for (const auto& f : j.at("factors")) d.factors.push_back({f.at("name"), number_at(f, "low"), number_at(f, "high")});
  read(j, "parameters", d.parameters);
  read(j, "held", d.held);
  read(j, "path_best_step", d.path_best_step);
  // designs stored before the surface was sized: one replicate count, no sizing
  d.replicates = j.value("replicates", 1);
  d.sizing =
      j.contains("sizing") && !j["sizing"].is_null() ? std::optional(j["sizing"].get<SurfaceSizing>()) : std::nullopt;
}

void to_json(json& j, const TargetSolution& s) {
  j = {{"coded", s.coded},          {"values", s.values},   {"predicted", s.predicted},
       {"pi_low", s.pi_low},        {"pi_high", s.pi_high}, {"distance_to_center", s.distance_to_center},
       {"parameters", s.parameters}};
  j["prediction_se_deg"] = s.prediction_se_deg ? json(*s.prediction_se_deg) : json(nullptr);
}
void from_json(const json& j, TargetSolution& s) {
  read(j, "coded", s.coded);
  read(j, "values", s.values);
  s.predicted = number_at(j, "predicted");
  s.pi_low = number_at(j, "pi_low");
  s.pi_high = number_at(j, "pi_high");
  s.distance_to_center = number_at(j, "distance_to_center");
  if (j.contains("prediction_se_deg") && !j["prediction_se_deg"].is_null())
    s.prediction_se_deg = number_at(j, "prediction_se_deg");
  s.parameters = j.at("parameters");
}

void to_json(json& j, const SurfaceObservation& o) {
  j = {{"coded", o.coded}, {"response", o.response}, {"replicates", o.replicates}};
}
void from_json(const json& j, SurfaceObservation& o) {
  read(j, "coded", o.coded);
  o.response = number_at(j, "response");
  read(j, "replicates", o.replicates);
}

void to_json(json& j, const SurfaceAnalysis& a) {
  j = a.regression;
  j["target_reachable"] = a.target_reachable;
  j["predicted_range"] = a.predicted_range;
  j["solutions"] = a.solutions;
  j["observations"] = a.observations;
  j["seed_noise"] = a.pure_error ? json(*a.pure_error) : json(nullptr);
}
void from_json(const json& j, SurfaceAnalysis& a) {
  a.regression = without(j, {"target_reachable", "predicted_range", "solutions", "observations", "seed_noise"});
  a.pure_error = j.contains("seed_noise") && !j["seed_noise"].is_null()
                     ? std::optional(j["seed_noise"].get<SeedNoise>())
                     : std::nullopt;
  a.r2 = number_at(j, "r2");
  read(j, "target_reachable", a.target_reachable);
  read(j, "predicted_range", a.predicted_range);
  read(j, "solutions", a.solutions);
  if (j.contains("observations")) read(j, "observations", a.observations);  // kept since 2026-12-24
}

// ---- verify ----

void to_json(json& j, const VerificationDesign& d) {
  j = {{"solution_rank", d.solution_rank}, {"solution", d.solution}};
}
void from_json(const json& j, VerificationDesign& d) {
  read(j, "solution_rank", d.solution_rank);
  read(j, "solution", d.solution);
}

void to_json(json& j, const VerificationAnalysis& a) {
  j = a.response;
  j.update({{"target_mean", a.target_mean},
            {"target_sd", a.target_sd},
            {"relative_error_percent", a.relative_error_percent},
            {"within_target_sd", a.within_target_sd},
            {"t", a.t},
            {"df", a.df},
            {"p", a.p},
            {"passed", a.passed}});
}
void from_json(const json& j, VerificationAnalysis& a) {
  a.response = j.get<SampleStats>();
  a.target_mean = number_at(j, "target_mean");
  a.target_sd = number_at(j, "target_sd");
  a.relative_error_percent = number_at(j, "relative_error_percent");
  read(j, "within_target_sd", a.within_target_sd);
  a.t = number_at(j, "t");
  a.df = number_at(j, "df");
  a.p = number_at(j, "p");
  read(j, "passed", a.passed);
}

// ---- ds ----

void to_json(json& j, const ResidualRecheck& r) { j = {{"tests", r.tests}, {"margin", r.margin}, {"first", r.first}}; }
void from_json(const json& j, ResidualRecheck& r) {
  read(j, "tests", r.tests);
  r.margin = number_at(j, "margin");
  read(j, "first", r.first);
}

void to_json(json& j, const ShearValidationDesign& d) {
  j = {{"parameters", d.parameters},
       {"levels_kPa", d.levels_kPa},
       {"measured_points", d.measured_points},
       {"aor_target", d.aor_target},
       {"aor_base", d.aor_base ? json(*d.aor_base) : json(nullptr)}};
  if (d.recheck) j["recheck"] = *d.recheck;
}
// Stages stored before ds_2 existed have no "recheck".
void from_json(const json& j, ShearValidationDesign& d) {
  d.parameters = j.at("parameters");
  read(j, "levels_kPa", d.levels_kPa);
  read(j, "measured_points", d.measured_points);
  read(j, "aor_target", d.aor_target);
  d.aor_base =
      j.at("aor_base").is_null() ? std::nullopt : std::optional<SampleStats>(j.at("aor_base").get<SampleStats>());
  d.recheck =
      j.contains("recheck") ? std::optional<ResidualRecheck>(j.at("recheck").get<ResidualRecheck>()) : std::nullopt;
}

namespace {
// Analyses stored before agreement existed (issue 16): a residual that passed is undetermined.
void read_agreement(const json& j, const doe::ResidualCheck& residual, doe::AgreementCheck& out) {
  if (j.contains("agreement")) {
    j.at("agreement").get_to(out);
    return;
  }
  out.alpha = residual.alpha;
  out.verdict = residual.significant ? doe::Agreement::fails : doe::Agreement::undetermined;
}
}  // namespace

void to_json(json& j, const ShearValidation& v) {
  j = v.design;
  j["before"] = v.before;
  j["simulated_points"] = v.simulated_points;
  j["significant"] = v.significant;
  j["residual"] = v.residual;
  j["agreement"] = v.agreement;
  j["unchecked"] = v.unchecked;
}
void from_json(const json& j, ShearValidation& v) {
  j.get_to(v.design);
  if (!v.design.aor_base) throw std::invalid_argument("ds analysis without aor_base");
  read(j, "before", v.before);
  read(j, "simulated_points", v.simulated_points);
  read(j, "significant", v.significant);
  if (j.contains("residual")) read(j, "residual", v.residual);  // not stored before issue 16
  read_agreement(j, v.residual, v.agreement);
  v.unchecked = j.value("unchecked", std::vector<std::string>{});
}

// ---- effects ----

void to_json(json& j, const EffectSeeds& s) { j = {{"seeds", s.seeds}, {"reason", s.reason}}; }
void from_json(const json& j, EffectSeeds& s) {
  read(j, "seeds", s.seeds);
  read(j, "reason", s.reason);
}

void to_json(json& j, const EffectsDesign& d) {
  j = {{"candidates", d.candidates}, {"seeds", d.seeds}};
  if (!d.values.empty()) j["values"] = d.values;
}
// Stages stored before the follow-up (effects_2) existed have no "seeds": one seed, as then.
void from_json(const json& j, EffectsDesign& d) {
  read(j, "candidates", d.candidates);
  d.values = j.value("values", std::map<std::string, std::vector<double>>{});
  d.seeds = j.value("seeds", EffectSeeds{});
}

void to_json(json& j, const EffectsAnalysis& a) {
  json table = json::object();
  for (const auto& [name, s] : a.signatures)
    table[name] = {{"parameter", s.parameter},   {"log_scale", s.log_scale}, {"values", s.values},
                   {"base_index", s.base_index}, {"shear_kPa", s.shear_kPa}, {"aor_deg", s.aor_deg}};
  j = {{"outcome", doe::to_string(a.outcome)},
       {"contenders", a.contenders},
       {"evidence", a.evidence},
       {"signatures", table},
       {"skipped", a.skipped},
       {"reason", a.reason},
       {"base_aor_mean_deg", a.base_aor_mean_deg},
       {"chosen", a.chosen ? json(*a.chosen) : json(nullptr)},
       {"seeds", a.seeds},
       {"too_noisy", a.too_noisy}};
  if (a.chosen_value) j["chosen_value"] = *a.chosen_value;
}
void from_json(const json& j, EffectsAnalysis& a) {
  a.outcome = doe::evidence_outcome(j.at("outcome").get<std::string>());
  read(j, "contenders", a.contenders);
  a.evidence = j.at("evidence");
  a.signatures.clear();
  for (const auto& [name, s] : j.at("signatures").items()) {
    doe::EffectSignature sig{name, s.at("parameter"), s.at("log_scale"), {}, 0, {}, {}};
    read(s, "values", sig.values);
    read(s, "base_index", sig.base_index);
    read(s, "shear_kPa", sig.shear_kPa);
    read(s, "aor_deg", sig.aor_deg);
    a.signatures.emplace(name, std::move(sig));
  }
  read(j, "skipped", a.skipped);
  read(j, "reason", a.reason);
  // stored before the recalibration ran every seed of the evidence: one seed's, the first
  a.base_aor_mean_deg = number_at(j, j.contains("base_aor_mean_deg") ? "base_aor_mean_deg" : "base_aor_seed0_deg");
  a.chosen = j.at("chosen").is_null() ? std::nullopt : std::optional<std::string>(j.at("chosen").get<std::string>());
  a.chosen_value = j.contains("chosen_value") ? std::optional<double>(number_at(j, "chosen_value")) : std::nullopt;
  a.seeds = j.value("seeds", EffectSeeds{});  // absent in stages stored before effects_2
  a.too_noisy = j.value("too_noisy", std::map<std::string, int>{});
}

// ---- recal ----

void to_json(json& j, const RecalibrationDesign& d) {
  j = {{"candidate", d.candidate}, {"parameter", d.parameter}, {"values", d.values}};
}
void from_json(const json& j, RecalibrationDesign& d) {
  read(j, "candidate", d.candidate);
  read(j, "parameter", d.parameter);
  read(j, "values", d.values);
}

void to_json(json& j, const Recalibration& r) {
  j = {{"candidate", r.candidate},
       {"parameter", r.parameter},
       {"value", r.value},
       {"value_interval", r.value_interval},
       {"predicted_shear_kPa", r.predicted_shear_kPa},
       {"predicted_aor_deg", r.predicted_aor_deg},
       {"misfit", r.misfit},
       {"misfit_df", r.misfit_df},
       {"misfit_p", r.misfit_p},
       {"aor_within_sd", r.aor_within_sd},
       {"at_bound", r.at_bound},
       {"fit_values", r.fit_values},
       {"fit_shear_kPa", r.fit_shear_kPa},
       {"fit_aor_deg", r.fit_aor_deg},
       {"shear_point_noise_kPa", r.shear_point_variance},
       {"aor_point_noise_deg", r.aor_point_variance},
       {"parameters", r.parameters}};
}
void from_json(const json& j, Recalibration& r) {
  read(j, "candidate", r.candidate);
  read(j, "parameter", r.parameter);
  r.value = number_at(j, "value");
  read(j, "predicted_shear_kPa", r.predicted_shear_kPa);
  r.predicted_aor_deg = number_at(j, "predicted_aor_deg");
  r.misfit = number_at(j, "misfit");
  read(j, "aor_within_sd", r.aor_within_sd);
  read(j, "at_bound", r.at_bound);
  read(j, "fit_values", r.fit_values);
  read(j, "fit_shear_kPa", r.fit_shear_kPa);
  read(j, "fit_aor_deg", r.fit_aor_deg);
  // absent in stages stored before the interval and the curves' noise were kept
  if (j.contains("value_interval")) {
    r.value_interval = j.at("value_interval").get<doe::ValueInterval>();
    r.misfit_df = j.at("misfit_df").get<int>();
    r.misfit_p = number_at(j, "misfit_p");
    r.shear_point_variance = j.at("shear_point_noise_kPa").get<std::vector<doe::PointVariance>>();
    r.aor_point_variance = j.at("aor_point_noise_deg").get<doe::PointVariance>();
  }
  r.parameters = j.at("parameters");
}

// ---- confirm ----

void to_json(json& j, const ConfirmationDesign& d) { j = {{"parameters", d.parameters}}; }
void from_json(const json& j, ConfirmationDesign& d) { d.parameters = j.at("parameters"); }

void to_json(json& j, const Confirmation& c) {
  j = {{"after", c.after},           {"simulated_points", c.simulated_points}, {"aor", c.aor},
       {"parameters", c.parameters}, {"aor_within_sd", c.aor_within_sd},       {"residual", c.residual},
       {"agreement", c.agreement}};
}
void from_json(const json& j, Confirmation& c) {
  read(j, "after", c.after);
  read(j, "simulated_points", c.simulated_points);
  read(j, "aor", c.aor);
  c.parameters = j.at("parameters");
  read(j, "aor_within_sd", c.aor_within_sd);
  if (j.contains("residual")) read(j, "residual", c.residual);  // not stored before issue 16
  read_agreement(j, c.residual, c.agreement);
}

}  // namespace soilcal::service
