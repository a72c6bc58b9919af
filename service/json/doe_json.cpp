#include "service/json/doe_json.hpp"

#include <cmath>

namespace soilcal::service {
namespace {
using nlohmann::json;

// JSON has no NaN or infinity: undefined statistics are null.
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
json number(const std::optional<double>& v) { return v ? number(*v) : json(nullptr); }

json row_to_json(const doe::AnovaRow& r) {
  json j{{"df", r.df}, {"ss", number(r.ss)}, {"ms", number(r.ms)}};
  if (r.F) j["F"] = number(*r.F);
  if (r.p) j["p"] = number(*r.p);
  return j;
}

json factor_map(const Eigen::VectorXd& x, const std::vector<std::string>& names) {
  json j = json::object();
  for (std::size_t i = 0; i < names.size(); ++i) j[names[i]] = x(static_cast<Eigen::Index>(i));
  return j;
}

}  // namespace

json design_to_json(const doe::Design& d, const std::vector<doe::Factor>& factors) {
  json j{{"kind", d.kind}, {"runs", json::array()}, {"factors", json::array()}};
  for (std::size_t c = 0; c < d.factor_names.size(); ++c) {
    json f{{"name", d.factor_names[c]}};
    if (c < factors.size())
      f.update({{"low", factors[c].low},
                {"high", factors[c].high},
                {"unit", factors[c].unit},
                {"log_scale", factors[c].log_scale}});
    j["factors"].push_back(f);
  }
  const Eigen::MatrixXd natural = factors.empty() ? Eigen::MatrixXd() : doe::to_natural(d, factors);
  for (int i = 0; i < d.runs(); ++i) {
    json run{{"std_order", i + 1},
             {"run_order", d.run_order[static_cast<std::size_t>(i)]},
             {"point_type", doe::to_string(d.point_types[static_cast<std::size_t>(i)])},
             {"coded", factor_map(d.coded.row(i).transpose(), d.factor_names)}};
    if (!factors.empty()) {
      json nat = json::object();
      for (std::size_t c = 0; c < factors.size(); ++c) nat[factors[c].name] = natural(i, static_cast<Eigen::Index>(c));
      run["natural"] = nat;
    }
    j["runs"].push_back(run);
  }
  return j;
}

json analysis_to_json(const doe::Fit& fit, const doe::Anova& a) {
  json j;
  j["terms"] = json::array();
  for (const auto& c : fit.coefficients) {
    json t{{"name", c.name},
           {"coef", number(c.estimate)},
           {"se", number(c.std_error)},
           {"t", number(c.t)},
           {"ci95", {number(c.ci95_low), number(c.ci95_high)}},
           {"vif", number(c.vif)}};
    if (c.name == "intercept") {
      j["intercept"] = t;
      continue;
    }
    for (const auto& r : a.terms)
      if (r.source == c.name) t.update({{"ss", number(r.ss)}, {"df", r.df}, {"F", number(r.F)}, {"p", number(r.p)}});
    j["terms"].push_back(t);
  }
  j["aliased_terms"] = fit.aliased_terms;
  j["model"] = row_to_json(a.model);
  j["residual"] = row_to_json(a.residual);
  j["total"] = row_to_json(a.total);
  j["lack_of_fit"] = a.lack_of_fit ? row_to_json(a.lack_of_fit->lack_of_fit) : json(nullptr);
  j["pure_error"] = a.lack_of_fit ? row_to_json(a.lack_of_fit->pure_error) : json(nullptr);
  j.update({{"r2", number(a.r2)},
            {"adj_r2", number(a.adj_r2)},
            {"pred_r2", number(a.pred_r2)},
            {"press", number(a.press)},
            {"std_dev", number(a.std_dev)},
            {"mean", number(a.mean)},
            {"cv_percent", number(a.cv_percent)},
            {"adeq_precision", number(a.adeq_precision)},
            {"rmse", number(a.rmse)},
            {"runs", fit.n},
            {"condition_number", number(fit.condition_number)}});
  return j;
}

json diagnosis_to_json(const doe::Diagnosis& d) {
  json rounds = json::array();
  for (const auto& r : d.rounds) {
    json cands = json::array();
    for (const auto& c : r.candidates)
      cands.push_back({{"term", c.term},
                       {"F", number(c.F)},
                       {"p", number(c.p)},
                       {"p_adjusted", number(c.p_adjusted)},
                       {"aliases", c.aliases}});
    rounds.push_back({{"added", r.added ? json(*r.added) : json(nullptr)}, {"candidates", cands}});
  }
  return {{"added_terms", d.added_terms},
          {"rmse_before", number(d.before.rmse)},
          {"rmse_after", number(d.after.rmse)},
          {"press_before", number(d.before.press)},
          {"press_after", number(d.after.press)},
          {"lof_p_before", number(d.before.lack_of_fit_p)},
          {"lof_p_after", number(d.after.lack_of_fit_p)},
          {"rounds", rounds}};
}

json solutions_to_json(const doe::TargetSolveResult& r, const std::vector<std::string>& names,
                       const std::vector<doe::Factor>& factors) {
  json list = json::array();
  for (const auto& s : r.solutions) {
    json one{{"x", factor_map(s.coded, names)},
             {"predicted", number(s.predicted)},
             {"pi_low", number(s.pi_low)},
             {"pi_high", number(s.pi_high)},
             {"distance_to_center", number(s.distance_to_center)},
             {"desirability", number(s.desirability)}};
    if (!factors.empty()) {
      json nat = json::object();
      for (std::size_t i = 0; i < factors.size(); ++i)
        nat[factors[i].name] = factors[i].to_natural(s.coded(static_cast<Eigen::Index>(i)));
      one["x_natural"] = nat;
    }
    list.push_back(one);
  }
  return list;
}

json path_to_json(const doe::SteepestPath& p, const std::vector<std::string>& names) {
  json points = json::array();
  for (const auto& pt : p.points)
    points.push_back({{"step", pt.step},
                      {"coded", factor_map(pt.coded, names)},
                      {"natural", factor_map(pt.natural, names)},
                      {"predicted", number(pt.predicted)},
                      {"clipped", pt.clipped}});
  return {{"direction", p.direction > 0 ? "ascent" : "descent"},
          {"gradient_coded", factor_map(p.gradient_coded, names)},
          {"target_step", p.target_step ? json(*p.target_step) : json(nullptr)},
          {"points", points}};
}

}  // namespace soilcal::service
