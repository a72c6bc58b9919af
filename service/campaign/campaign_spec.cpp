#include "service/campaign/campaign_spec.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <set>
#include <string_view>

#include "core/range_error.hpp"
#include "core/rigs/presets.hpp"
#include "core/rigs/soil_parameters.hpp"
#include "doe/solve_target.hpp"
#include "doe/steepest_path.hpp"
#include "service/campaign/measurements.hpp"
#include "service/pipeline/effect_catalogue.hpp"

namespace soilcal::service {
namespace {
using nlohmann::json;

class Reader {
 public:
  explicit Reader(std::vector<FieldError>& errors) : errors_(errors) {}

  void error(const std::string& field, const std::string& problem) { errors_.push_back({field, problem}); }

  // Unknown keys are errors: a typo must not silently fall back to a default.
  void only(const json& obj, const std::string& where, const std::set<std::string>& keys) {
    if (!obj.is_object()) return;
    for (const auto& [k, v] : obj.items())
      if (!keys.count(k)) {
        std::string allowed;
        for (const auto& a : keys) allowed += (allowed.empty() ? "" : ", ") + a;
        error(where.empty() ? k : where + "." + k, "unknown field (allowed: " + allowed + ")");
      }
  }

  const json* object(const json& parent, const std::string& key, const std::string& field) {
    if (!parent.contains(key)) return nullptr;
    if (!parent[key].is_object()) {
      error(field, "must be an object");
      return nullptr;
    }
    return &parent[key];
  }

  void number(const json* obj, const std::string& key, const std::string& field, double& out, double min, double max,
              bool min_open = false) {
    if (!obj || !obj->contains(key)) return;
    const json& v = (*obj)[key];
    if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < min || v.get<double>() > max ||
        (min_open && v.get<double>() == min)) {
      error(field, "must be a number in " + core::interval_text({min_open ? '(' : '[', min, max, ']'}));
      return;
    }
    out = v.get<double>();
  }

  void integer(const json* obj, const std::string& key, const std::string& field, int& out, int min, int max) {
    if (!obj || !obj->contains(key)) return;
    const json& v = (*obj)[key];
    if (!v.is_number_integer() || v.get<long long>() < min || v.get<long long>() > max) {
      error(field, "must be an integer in " + core::interval_text({'[', double(min), double(max), ']'}));
      return;
    }
    out = v.get<int>();
  }

  void choice(const json* obj, const std::string& key, const std::string& field, std::string& out,
              const std::set<std::string>& allowed) {
    if (!obj || !obj->contains(key)) return;
    const json& v = (*obj)[key];
    if (!v.is_string() || !allowed.count(v.get<std::string>())) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      error(field, "must be one of: " + list);
      return;
    }
    out = v.get<std::string>();
  }

  /// A string naming one of `names` (pairs of spec name and value), listed in the error sorted.
  template <class E, std::size_t N>
  void choice(const json* obj, const std::string& key, const std::string& field, E& out,
              const std::array<std::pair<std::string_view, E>, N>& names) {
    if (!obj || !obj->contains(key)) return;
    const json& v = (*obj)[key];
    for (const auto& [name, value] : names)
      if (v.is_string() && v.get<std::string>() == name) {
        out = value;
        return;
      }
    std::set<std::string> allowed;
    for (const auto& [name, value] : names) allowed.insert(std::string(name));
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    error(field, "must be one of: " + list);
  }

 private:
  std::vector<FieldError>& errors_;
};

using core::parameter_table;

constexpr std::array<std::pair<std::string_view, doe::StepRule>, 2> kStepRules{
    {{"sign", doe::StepRule::sign_only}, {"proportional", doe::StepRule::proportional}}};
constexpr std::array<std::pair<std::string_view, doe::Preference>, 2> kPreferences{
    {{"nearest_center", doe::Preference::nearest_center}, {"desirability", doe::Preference::desirability}}};

template <class E, std::size_t N>
std::string name_in(const std::array<std::pair<std::string_view, E>, N>& names, E value) {
  for (const auto& [name, v] : names)
    if (v == value) return std::string(name);
  return "unknown";
}

// Liu et al. 2023, Table 1: the nine screening factors A..I with their levels.
std::vector<FactorSpec> default_factors() {
  std::vector<FactorSpec> f;
  for (const auto& p : parameter_table())
    if (!p.factor.empty()) f.push_back({std::string(p.name), std::string(p.factor), p.pb_low, p.pb_high, false});
  return f;
}

std::string known_names() {
  std::string names;
  for (const auto& p : parameter_table()) names += (names.empty() ? "" : ", ") + std::string(p.name);
  return names;
}

// Parameters are looked up by full name only here (letters are symbols, not names).
std::optional<core::ParameterInfo> parameter_named(const std::string& name) {
  for (const auto& p : parameter_table())
    if (p.name == name) return p;
  return std::nullopt;
}

// {"parameter name": value, ...}: known names, values in their allowed ranges.
void read_parameter_values(Reader& r, const json& obj, const std::string& where, std::map<std::string, double>& out) {
  for (const auto& [k, v] : obj.items()) {
    const auto info = parameter_named(k);
    if (!info) {
      r.error(where + "." + k, "unknown parameter (known: " + known_names() + ")");
      continue;
    }
    double value = core::SoilParameters{}.*(info->field);
    r.number(&obj, k, where + "." + k, value, info->min, info->max, info->min_open);
    // An on/off switch (bonds_enabled): 0.5 would be neither, and the rig tests == 1.
    if (info->is_switch && v.is_number() && v.get<double>() != info->min && v.get<double>() != info->max)
      r.error(where + "." + k,
              "is an on/off switch: " + core::format_number(info->min) + " or " + core::format_number(info->max));
    out[k] = value;
  }
}

void read_identity(Reader& r, const json& body, CampaignSpec& spec) {
  if (body.contains("name")) {
    if (!body["name"].is_string() || body["name"].get<std::string>().empty() ||
        body["name"].get<std::string>().size() > 200)
      r.error("name", "must be a string of 1..200 characters");
    else spec.name = body["name"].get<std::string>();
  }
  r.choice(&body, "rig", "rig", spec.rig, {"aor"});
  r.choice(&body, "preset", "preset", spec.preset, {"quick", "standard", "paper"});
  r.choice(&body, "rolling", "rolling", spec.rolling, {"epsd", "type_a"});
  if (body.contains("seed")) {
    if (!body["seed"].is_number_unsigned() && !(body["seed"].is_number_integer() && body["seed"].get<long long>() >= 0))
      r.error("seed", "must be a non-negative integer");
    else spec.seed = body["seed"].get<std::uint64_t>();
  }
}

// factors[i].symbol: 1..16 letters, digits or '_', starting with a letter.
bool valid_symbol(const std::string& sym) {
  return !sym.empty() && sym.size() <= 16 && std::isalpha(static_cast<unsigned char>(sym[0])) &&
         std::all_of(sym.begin(), sym.end(), [](unsigned char c) { return std::isalnum(c) || c == '_'; });
}

// One {parameter, symbol, low, high, log_scale} of "factors"; nullopt if it names no parameter.
std::optional<FactorSpec> read_factor(Reader& r, const json& f, std::size_t i, std::set<std::string>& seen) {
  const std::string where = "factors[" + std::to_string(i) + "]";
  if (!f.is_object()) {
    r.error(where, "must be an object {parameter, low, high}");
    return std::nullopt;
  }
  r.only(f, where, {"parameter", "symbol", "low", "high", "log_scale"});
  FactorSpec fac;
  std::optional<core::ParameterInfo> info;
  if (!f.contains("parameter") || !f["parameter"].is_string() ||
      !(info = parameter_named(f["parameter"].get<std::string>()))) {
    r.error(where + ".parameter", "must name a known parameter (" + known_names() + ")");
    return std::nullopt;
  }
  fac.parameter = std::string(info->name);
  if (!seen.insert(fac.parameter).second) r.error(where + ".parameter", "appears twice");
  fac.symbol = info->factor.empty() ? std::string(1, static_cast<char>('A' + i)) : std::string(info->factor);
  if (f.contains("symbol")) {
    const std::string sym = f["symbol"].is_string() ? f["symbol"].get<std::string>() : "";
    if (!valid_symbol(sym)) r.error(where + ".symbol", "must be 1..16 letters, digits or '_', starting with a letter");
    else fac.symbol = sym;
  }
  fac.low = std::nan(""), fac.high = std::nan("");
  r.number(&f, "low", where + ".low", fac.low, info->min, info->max, info->min_open);
  r.number(&f, "high", where + ".high", fac.high, info->min, info->max, info->min_open);
  if (!f.contains("low") || !f.contains("high")) r.error(where, "needs low and high");
  else if (std::isfinite(fac.low) && std::isfinite(fac.high) && !(fac.low < fac.high))
    r.error(where + ".high", "must be greater than low");
  if (f.contains("log_scale")) {
    if (!f["log_scale"].is_boolean()) r.error(where + ".log_scale", "must be true or false");
    else fac.log_scale = f["log_scale"].get<bool>();
    if (fac.log_scale && !(fac.low > 0)) r.error(where + ".low", "must be > 0 for a log-scale factor");
  }
  return fac;
}

void read_factors(Reader& r, const json& body, CampaignSpec& spec) {
  if (!body.contains("factors")) {
    spec.factors = default_factors();
    return;
  }
  const json& fs = body["factors"];
  if (!fs.is_array() || fs.empty() || fs.size() > 23) {
    r.error("factors", "must be an array of 1..23 factors");
    return;
  }
  std::set<std::string> seen;
  for (std::size_t i = 0; i < fs.size(); ++i)
    if (auto fac = read_factor(r, fs[i], i, seen)) spec.factors.push_back(*fac);
  std::set<std::string> symbols;
  for (const auto& f : spec.factors)
    if (!symbols.insert(f.symbol).second) r.error("factors", "symbol '" + f.symbol + "' is used twice");
}

void read_target(Reader& r, const json& body, CampaignSpec& spec) {
  const json* t = r.object(body, "target", "target");
  if (!t) return;
  r.only(*t, "target", {"aor_mean_deg", "aor_sd_deg", "replicates", "aor_estimator"});
  std::set<std::string> estimators;
  for (core::HeapEstimator e : core::all_heap_estimators) estimators.emplace(core::heap_estimator_name(e));
  r.choice(t, "aor_estimator", "target.aor_estimator", spec.target.aor_estimator, estimators);
  r.number(t, "aor_mean_deg", "target.aor_mean_deg", spec.target.mean_deg, 5.0, 85.0);
  r.number(t, "aor_sd_deg", "target.aor_sd_deg", spec.target.sd_deg, 0.0, 30.0);
  r.integer(t, "replicates", "target.replicates", spec.target.replicates, 1, 1000);
}

// plan.pb, plan.sa, plan.bb, plan.solve and plan.verify: the calibration's stages.
void read_calibration_plan(Reader& r, const json& plan, CampaignSpec& spec) {
  if (const json* pilot = r.object(plan, "pilot", "plan.pilot")) {
    r.only(*pilot, "plan.pilot", {"replicates"});
    r.integer(pilot, "replicates", "plan.pilot.replicates", spec.pilot.replicates, 0, 50);
    if (spec.pilot.replicates == 1) r.error("plan.pilot.replicates", "must be 0 (no pilot) or at least 2 (an sd)");
  }
  r.integer(&plan, "max_runs", "plan.max_runs", spec.max_runs, 13, 5000);
  if (const json* pb = r.object(plan, "pb", "plan.pb")) {
    r.only(*pb, "plan.pb", {"runs", "center_points", "replicates", "max_factors", "alpha", "detectable_deg"});
    r.integer(pb, "runs", "plan.pb.runs", spec.pb.runs, 8, 24);
    if (!std::set<int>{8, 12, 16, 20, 24}.count(spec.pb.runs))
      r.error("plan.pb.runs", "must be one of 8, 12, 16, 20, 24");
    r.integer(pb, "center_points", "plan.pb.center_points", spec.pb.center_points, 0, 10);
    r.integer(pb, "replicates", "plan.pb.replicates", spec.pb.replicates, 1, 10);
    r.integer(pb, "max_factors", "plan.pb.max_factors", spec.pb.max_factors, 2, 7);
    r.number(pb, "alpha", "plan.pb.alpha", spec.pb.alpha, 1e-4, 0.5);
    r.number(pb, "detectable_deg", "plan.pb.detectable_deg", spec.pb.detectable_deg, 0.05, 45.0);
  }
  if (const json* sa = r.object(plan, "sa", "plan.sa")) {
    r.only(*sa, "plan.sa", {"steps", "replicates", "step_coded", "rule", "check_replicates"});
    r.integer(sa, "steps", "plan.sa.steps", spec.sa.steps, 2, 20);
    r.integer(sa, "replicates", "plan.sa.replicates", spec.sa.replicates, 1, 10);
    r.integer(sa, "check_replicates", "plan.sa.check_replicates", spec.sa.check_replicates, 0, 20);
    r.number(sa, "step_coded", "plan.sa.step_coded", spec.sa.step_coded, 0.05, 2.0);
    r.choice(sa, "rule", "plan.sa.rule", spec.sa.rule, kStepRules);
  }
  if (const json* bb = r.object(plan, "bb", "plan.bb")) {
    r.only(*bb, "plan.bb", {"center_points", "replicates", "prediction_se_deg"});
    r.integer(bb, "center_points", "plan.bb.center_points", spec.bb.center_points, 1, 10);
    r.integer(bb, "replicates", "plan.bb.replicates", spec.bb.replicates, 1, 5);
    r.number(bb, "prediction_se_deg", "plan.bb.prediction_se_deg", spec.bb.prediction_se_deg, 0.0, 45.0);
  }
  if (const json* so = r.object(plan, "solve", "plan.solve")) {
    r.only(*so, "plan.solve", {"preference", "starts"});
    r.choice(so, "preference", "plan.solve.preference", spec.solve.preference, kPreferences);
    r.integer(so, "starts", "plan.solve.starts", spec.solve.starts, 1, 1000);
  }
  if (const json* v = r.object(plan, "verify", "plan.verify")) {
    r.only(*v, "plan.verify", {"replicates", "max_attempts", "alpha"});
    r.integer(v, "replicates", "plan.verify.replicates", spec.verify.replicates, 2, 50);
    r.integer(v, "max_attempts", "plan.verify.max_attempts", spec.verify.max_attempts, 1, 5);
    r.number(v, "alpha", "plan.verify.alpha", spec.verify.alpha, 1e-4, 0.5);
  }
}

// plan.validate.candidates: a non-empty list of distinct effect names from the catalogue.
void read_candidates(Reader& r, const json& c, CampaignSpec& spec) {
  const auto known = effect_candidate_names();
  std::string list;
  for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
  std::vector<std::string> names;
  bool ok = c.is_array() && !c.empty();
  if (ok)
    for (const auto& n : c) {
      if (!n.is_string() || std::find(known.begin(), known.end(), n.get<std::string>()) == known.end() ||
          std::find(names.begin(), names.end(), n.get<std::string>()) != names.end()) {
        ok = false;
        break;
      }
      names.push_back(n.get<std::string>());
    }
  if (!ok) r.error("plan.validate.candidates", "must be a non-empty list of distinct names from: " + list);
  else spec.validate.candidates = names;
}

void read_validation_plan(Reader& r, const json& plan, CampaignSpec& spec) {
  const json* v = r.object(plan, "validate", "plan.validate");
  if (!v) return;
  r.only(
      *v, "plan.validate",
      {"enabled", "replicates", "aor_replicates", "alpha", "min_explained_fraction", "candidates", "confirm_replicates",
       "effect_seeds", "max_effect_seeds", "aor_tolerance_deg", "shear_tolerance", "shear_rig"});
  if (v->contains("enabled")) {
    if (!(*v)["enabled"].is_boolean()) r.error("plan.validate.enabled", "must be true or false");
    else spec.validate.enabled = (*v)["enabled"].get<bool>();
  }
  r.integer(v, "replicates", "plan.validate.replicates", spec.validate.replicates, 1, 10);
  r.integer(v, "aor_replicates", "plan.validate.aor_replicates", spec.validate.aor_replicates, 2, 20);
  r.integer(v, "confirm_replicates", "plan.validate.confirm_replicates", spec.validate.confirm_replicates, 1, 10);
  r.integer(v, "effect_seeds", "plan.validate.effect_seeds", spec.validate.effect_seeds, 1, 10);
  r.integer(v, "max_effect_seeds", "plan.validate.max_effect_seeds", spec.validate.max_effect_seeds, 1, 10);
  r.number(v, "alpha", "plan.validate.alpha", spec.validate.alpha, 1e-4, 0.5);
  r.number(v, "aor_tolerance_deg", "plan.validate.aor_tolerance_deg", spec.validate.aor_tolerance_deg, 0.1, 45.0);
  r.number(v, "shear_tolerance", "plan.validate.shear_tolerance", spec.validate.shear_tolerance, 0.01, 1.0);
  r.number(v, "min_explained_fraction", "plan.validate.min_explained_fraction", spec.validate.min_explained_fraction,
           0.05, 1.0);
  r.choice(v, "shear_rig", "plan.validate.shear_rig", spec.validate.shear_rig, {"preset", "fine"});
  if (v->contains("candidates")) read_candidates(r, (*v)["candidates"], spec);
}

void read_plan(Reader& r, const json& body, CampaignSpec& spec) {
  const json* plan = r.object(body, "plan", "plan");
  if (!plan) return;
  r.only(*plan, "plan", {"pilot", "max_runs", "pb", "sa", "bb", "solve", "verify", "validate"});
  read_calibration_plan(r, *plan, spec);
  read_validation_plan(r, *plan, spec);
}

// calibrated_parameters and measurements: what the validation stages start from.
void read_validation_inputs(Reader& r, const json& body, CampaignSpec& spec) {
  if (const json* cal = r.object(body, "calibrated_parameters", "calibrated_parameters")) {
    read_parameter_values(r, *cal, "calibrated_parameters", spec.calibrated);
    if (cal->empty()) r.error("calibrated_parameters", "must name at least one parameter");
  }
  if (!body.contains("measurements")) return;
  if (!body["measurements"].is_object()) {
    r.error("measurements", "must be an object (as POST .../measurements)");
    return;
  }
  const auto m = parse_measurements(body["measurements"]);
  if (const auto* errs = std::get_if<std::vector<FieldError>>(&m))
    for (const auto& e : *errs) r.error("measurements." + e.field, e.problem);
  else spec.measurements = body["measurements"];
}

void read_execution(Reader& r, const json& body, CampaignSpec& spec) {
  const json* e = r.object(body, "execution", "execution");
  if (!e) return;
  r.only(*e, "execution", {"executor", "time_limit_s", "retries"});
  r.choice(e, "executor", "execution.executor", spec.execution.executor, {"local", "slurm"});
  r.number(e, "time_limit_s", "execution.time_limit_s", spec.execution.time_limit_s, 1.0, 86400.0);
  r.integer(e, "retries", "execution.retries", spec.execution.retries, 0, 10);
}

// What no single field shows: enough screening runs for the factors, no factor also fixed.
// What the preset decides when the body does not: how the heap is read (the preset's response
// estimator, core/rigs/presets.hpp), the pilot and the re-run of the path's best step (neither
// on quick: it is a smoke test, and its seed sd of 2-7 deg would size the screening to hundreds
// of runs).
void apply_preset_defaults(const json& body, CampaignSpec& spec) {
  core::Preset preset = core::Preset::standard;
  try {
    preset = core::preset_from_name(spec.preset);
  } catch (const std::invalid_argument&) {
    return;  // read_identity has reported the field
  }
  if (spec.target.aor_estimator.empty())
    spec.target.aor_estimator = std::string(core::heap_estimator_name(core::aor_coarse_graining(preset).response));
  const json* plan = body.contains("plan") && body["plan"].is_object() ? &body["plan"] : nullptr;
  auto given = [&](const char* section, const char* key) {
    return plan && plan->contains(section) && (*plan)[section].is_object() && (*plan)[section].contains(key);
  };
  if (preset != core::Preset::quick) return;
  if (!given("pilot", "replicates")) spec.pilot.replicates = 0;
  if (!given("sa", "check_replicates")) spec.sa.check_replicates = 0;
}

void check_consistency(Reader& r, const CampaignSpec& spec) {
  if (static_cast<int>(spec.factors.size()) > spec.pb.runs - 1)
    r.error("factors", std::to_string(spec.factors.size()) + " factors need a screening design of more than " +
                           std::to_string(spec.pb.runs) + " runs (plan.pb.runs)");
  if (static_cast<int>(spec.factors.size()) < 2) r.error("factors", "at least 2 factors are needed");
  for (const auto& f : spec.factors)
    if (spec.fixed.count(f.parameter)) r.error("fixed." + f.parameter, "is also a factor; it cannot be fixed");
}

}  // namespace

CampaignSpec::Path::Path() : rule(doe::StepRule::sign_only) {}
CampaignSpec::Solve::Solve() : preference(doe::Preference::nearest_center) {}

std::string spec_name(doe::StepRule rule) { return name_in(kStepRules, rule); }
std::string spec_name(doe::Preference preference) { return name_in(kPreferences, preference); }

std::variant<CampaignSpec, std::vector<FieldError>> parse_campaign_spec(const json& body) {
  if (!body.is_object()) return std::vector<FieldError>{{"", "the body must be a JSON object"}};
  std::vector<FieldError> errors;
  Reader r(errors);
  CampaignSpec spec;
  r.only(body, "",
         {"name", "rig", "preset", "rolling", "seed", "factors", "fixed", "target", "plan", "execution",
          "calibrated_parameters", "measurements"});
  read_identity(r, body, spec);
  read_factors(r, body, spec);
  if (const json* fixed = r.object(body, "fixed", "fixed")) read_parameter_values(r, *fixed, "fixed", spec.fixed);
  read_target(r, body, spec);
  read_plan(r, body, spec);
  read_validation_inputs(r, body, spec);
  read_execution(r, body, spec);
  apply_preset_defaults(body, spec);
  check_consistency(r, spec);
  if (!errors.empty()) return errors;
  return spec;
}

json to_json(const CampaignSpec& s) {
  json out;
  json factors = json::array();
  for (const auto& f : s.factors)
    factors.push_back({{"parameter", f.parameter},
                       {"symbol", f.symbol},
                       {"low", f.low},
                       {"high", f.high},
                       {"log_scale", f.log_scale}});
  out = {
      {"name", s.name},
      {"rig", s.rig},
      {"preset", s.preset},
      {"rolling", s.rolling},
      {"seed", s.seed},
      {"factors", factors},
      {"fixed", s.fixed},
      {"target",
       {{"aor_mean_deg", s.target.mean_deg},
        {"aor_sd_deg", s.target.sd_deg},
        {"replicates", s.target.replicates},
        {"aor_estimator", s.target.aor_estimator}}},
      {"plan",
       {{"pilot", {{"replicates", s.pilot.replicates}}},
        {"max_runs", s.max_runs},
        {"pb",
         {{"detectable_deg", s.pb.detectable_deg},
          {"runs", s.pb.runs},
          {"center_points", s.pb.center_points},
          {"replicates", s.pb.replicates},
          {"max_factors", s.pb.max_factors},
          {"alpha", s.pb.alpha}}},
        {"sa",
         {{"steps", s.sa.steps},
          {"replicates", s.sa.replicates},
          {"check_replicates", s.sa.check_replicates},
          {"step_coded", s.sa.step_coded},
          {"rule", spec_name(s.sa.rule)}}},
        {"bb",
         {{"center_points", s.bb.center_points},
          {"replicates", s.bb.replicates},
          {"prediction_se_deg", s.bb.prediction_se_deg}}},
        {"solve", {{"preference", spec_name(s.solve.preference)}, {"starts", s.solve.starts}}},
        {"verify",
         {{"replicates", s.verify.replicates}, {"max_attempts", s.verify.max_attempts}, {"alpha", s.verify.alpha}}}}},
      {"execution",
       {{"executor", s.execution.executor},
        {"time_limit_s", s.execution.time_limit_s},
        {"retries", s.execution.retries}}}};
  out["plan"]["validate"] = {{"enabled", s.validate.enabled},
                             {"replicates", s.validate.replicates},
                             {"aor_replicates", s.validate.aor_replicates},
                             {"alpha", s.validate.alpha},
                             {"min_explained_fraction", s.validate.min_explained_fraction},
                             {"candidates", s.validate.candidates},
                             {"confirm_replicates", s.validate.confirm_replicates},
                             {"effect_seeds", s.validate.effect_seeds},
                             {"max_effect_seeds", s.validate.max_effect_seeds},
                             {"aor_tolerance_deg", s.validate.aor_tolerance_deg},
                             {"shear_tolerance", s.validate.shear_tolerance},
                             {"shear_rig", s.validate.shear_rig}};
  if (!s.calibrated.empty()) out["calibrated_parameters"] = s.calibrated;
  if (!s.measurements.is_null()) out["measurements"] = s.measurements;
  return out;
}

json parameter_set(const CampaignSpec& spec, const std::map<std::string, double>& factor_values) {
  json p = json::object();
  const core::SoilParameters table6;
  for (const auto& info : parameter_table()) p[std::string(info.name)] = table6.*(info.field);
  for (const auto& [k, v] : spec.fixed) p[k] = v;
  for (const auto& [k, v] : factor_values) p[k] = v;
  return p;
}

}  // namespace soilcal::service
