#include "service/json/evidence_json.hpp"

#include <cmath>
#include <stdexcept>

#include "service/json/json_read.hpp"

namespace soilcal::doe {
using nlohmann::json;
using service::number_at;

void to_json(json& j, const ObservableResidual& o) {
  j = {{"test", o.test},
       {"normal_stress_kPa", o.normal_stress_kPa},
       {"residual", o.residual},
       {"standard_error", o.standard_error},
       {"t", o.t},
       {"df", o.df},
       {"p", o.p},
       {"chi2", o.chi2},
       {"significant", o.significant}};
}
void from_json(const json& j, ObservableResidual& o) {
  j.at("test").get_to(o.test);
  o.normal_stress_kPa = number_at(j, "normal_stress_kPa");
  o.residual = number_at(j, "residual");
  o.standard_error = number_at(j, "standard_error");
  o.t = number_at(j, "t");
  o.df = number_at(j, "df");
  o.p = number_at(j, "p");
  o.chi2 = number_at(j, "chi2");
  j.at("significant").get_to(o.significant);
}

void to_json(json& j, const TestResidual& t) {
  j = {{"test", t.test}, {"levels", t.levels}, {"chi2", t.chi2}, {"p", t.p}, {"significant", t.significant}};
  if (t.F_df > 0) j["F"] = t.F, j["F_df"] = t.F_df;
}
void from_json(const json& j, TestResidual& t) {
  j.at("test").get_to(t.test);
  j.at("levels").get_to(t.levels);
  t.chi2 = number_at(j, "chi2");
  t.p = number_at(j, "p");
  j.at("significant").get_to(t.significant);
  if (j.contains("F_df")) t.F = number_at(j, "F"), t.F_df = number_at(j, "F_df");  // absent before the F test
}

void to_json(json& j, const ResidualCheck& c) {
  j = {{"observables", c.observables},   {"tests", c.tests},       {"joint_chi2", c.joint_chi2},
       {"joint_p", c.joint_p},           {"joint_df", c.joint_df}, {"significant", c.significant},
       {"failed_tests", c.failed_tests}, {"alpha", c.alpha}};
}
void from_json(const json& j, ResidualCheck& c) {
  j.at("observables").get_to(c.observables);
  j.at("tests").get_to(c.tests);
  c.joint_chi2 = number_at(j, "joint_chi2");
  c.joint_p = number_at(j, "joint_p");
  j.at("joint_df").get_to(c.joint_df);
  j.at("significant").get_to(c.significant);
  j.at("failed_tests").get_to(c.failed_tests);
  c.alpha = number_at(j, "alpha");
}

void to_json(json& j, const ObservableAgreement& a) {
  j = {{"test", a.test},
       {"normal_stress_kPa", a.normal_stress_kPa},
       {"interval", json::array({a.low, a.high})},
       {"standard_error", a.standard_error},
       {"tolerance", a.tolerance},
       {"within", a.within},
       {"standard_error_needed", a.standard_error_needed}};
}
void from_json(const json& j, ObservableAgreement& a) {
  j.at("test").get_to(a.test);
  a.normal_stress_kPa = number_at(j, "normal_stress_kPa");
  a.low = j.at("interval").at(0).get<double>();
  a.high = j.at("interval").at(1).get<double>();
  a.standard_error = number_at(j, "standard_error");
  a.tolerance = number_at(j, "tolerance");
  j.at("within").get_to(a.within);
  a.standard_error_needed = number_at(j, "standard_error_needed");
}

void to_json(json& j, const TestAgreement& t) { j = {{"test", t.test}, {"verdict", to_string(t.verdict)}}; }
void from_json(const json& j, TestAgreement& t) {
  j.at("test").get_to(t.test);
  t.verdict = agreement(j.at("verdict").get<std::string>());
}

void to_json(json& j, const AgreementCheck& c) {
  j = {{"verdict", to_string(c.verdict)}, {"tests", c.tests}, {"observables", c.observables}, {"alpha", c.alpha}};
}
void from_json(const json& j, AgreementCheck& c) {
  c.verdict = agreement(j.at("verdict").get<std::string>());
  j.at("tests").get_to(c.tests);
  j.at("observables").get_to(c.observables);
  c.alpha = number_at(j, "alpha");
}

Agreement agreement(const std::string& name) {
  for (Agreement a : {Agreement::agrees, Agreement::undetermined, Agreement::fails})
    if (name == to_string(a)) return a;
  throw std::invalid_argument("unknown agreement verdict '" + name + "'");
}

void to_json(json& j, const Interval& i) { j = json::array({i.low, i.high}); }

void to_json(json& j, const ValueInterval& i) {
  j = {{"low", i.low},           {"high", i.high},           {"level", i.level},
       {"open_low", i.open_low}, {"open_high", i.open_high}, {"dispersion", i.dispersion}};
}
void from_json(const json& j, ValueInterval& i) {
  i.low = number_at(j, "low");
  i.high = number_at(j, "high");
  i.level = number_at(j, "level");
  i.open_low = j.at("open_low").get<bool>();
  i.open_high = j.at("open_high").get<bool>();
  i.dispersion = number_at(j, "dispersion");
}

void to_json(json& j, const PointVariance& v) { j = {{"sd", std::sqrt(v.var)}, {"df", v.df}}; }
void from_json(const json& j, PointVariance& v) {
  const double sd = number_at(j, "sd");
  v = {sd * sd, number_at(j, "df")};
}

void to_json(json& j, const SignaturePrecision& p) {
  j = {{"worst_ratio", p.worst_ratio},
       {"worst_test", p.worst_test},
       {"worst_normal_stress_kPa", p.worst_normal_stress_kPa},
       {"too_noisy", p.too_noisy},
       {"seeds_needed", p.seeds_needed}};
}

void to_json(json& j, const SeparationPoint& p) {
  j = {{"test", p.test},
       {"normal_stress_kPa", p.normal_stress_kPa},
       {"measured", p.measured},
       {"predicted_difference", p.predicted_difference},
       {"standard_error", p.standard_error},
       {"z", p.z},
       {"replicates_for_power", p.replicates_for_power},
       {"reachable", p.reachable}};
}

void to_json(json& j, const Separation& s) { j = {{"a", s.a}, {"b", s.b}, {"points", s.points}}; }

void to_json(json& j, const CandidateEvidence& c) {
  j = {{"name", c.name},
       {"parameter", c.parameter},
       {"value", c.value},
       {"base_value", c.base_value},
       {"at_bound", c.at_bound},
       {"log_likelihood", c.log_likelihood},
       {"aicc", c.aicc},
       {"delta_aicc", c.delta_aicc},
       {"gain_over_base", c.gain_over_base},
       {"likelihood_ratio", c.likelihood_ratio},
       {"likelihood_ratio_p", c.likelihood_ratio_p},
       {"explained_fraction", c.explained_fraction},
       {"explained_interval", c.explained_interval},
       {"value_interval", c.value_interval},
       {"selection_frequency", c.selection_frequency},
       {"explains", c.explains},
       {"predicted_change", c.predicted_change},
       {"precision", c.precision},
       {"ruled_out", c.ruled_out}};
}

void to_json(json& j, const EvidenceReport& r) {
  j = {{"outcome", to_string(r.outcome)},
       {"reason", r.reason},
       {"observations", r.observations},
       {"base_log_likelihood", r.base_log_likelihood},
       {"base_aicc", r.base_aicc},
       {"candidates", r.candidates},
       {"winner", r.winner >= 0 ? json(r.candidates.at(static_cast<std::size_t>(r.winner)).name) : json(nullptr)},
       {"contenders", r.contenders},
       {"winner_margin", r.winner_margin},
       {"separations", r.separations}};
}

void to_json(json& j, const CandidateSignature& s) {
  j = {{"parameter", s.parameter},
       {"log_scale", s.log_scale},
       {"values", s.values},
       {"base_index", s.base_index},
       {"mean", s.mean},
       {"standard_error", s.standard_error},
       {"change_standard_error", s.change_standard_error},
       {"seeds", s.seeds}};
}

EvidenceOutcome evidence_outcome(const std::string& name) {
  for (EvidenceOutcome o : {EvidenceOutcome::identified, EvidenceOutcome::nothing_to_add, EvidenceOutcome::undetermined,
                            EvidenceOutcome::unexplained})
    if (name == to_string(o)) return o;
  throw std::invalid_argument("no evidence outcome is called '" + name + "'");
}

}  // namespace soilcal::doe
