#include "service/cli/anova_report.hpp"

#include <cstdio>
#include <string>

namespace soilcal::service {
namespace {

template <class... T>
std::string fmt(const char* format, T... values) {
  char buf[128];
  std::snprintf(buf, sizeof buf, format, values...);
  return buf;
}

std::string p_text(const std::optional<double>& p) {
  if (!p) return "";
  return *p < 0.0001 ? "< 0.0001" : fmt("%.4f", *p);
}

void print_row(std::ostream& out, const std::string& source, const doe::AnovaRow& r, const char* note = "") {
  out << fmt("%-14s", source.c_str()) << fmt("%14.4f", r.ss) << fmt("%5d", r.df)
      << fmt("%14.4f", r.ms) << (r.F ? fmt("%10.2f", *r.F) : std::string(10, ' '))
      << fmt("%10s", p_text(r.p).c_str()) << "  " << note << '\n';
}

}  // namespace

void print_anova_report(std::ostream& out, const doe::Dataset& data, const doe::Fit& fit, const doe::Anova& a,
                        const std::vector<std::string>& removed) {
  out << "Response " << data.response_name << ", " << fit.n << " runs, " << fit.parameters() << " model terms\n";
  if (!fit.aliased_terms.empty()) {
    out << "Aliased (not estimable from this design, dropped):";
    for (const auto& t : fit.aliased_terms) out << ' ' << t;
    out << '\n';
  }
  if (!removed.empty()) {
    out << "Removed by backward elimination:";
    for (const auto& t : removed) out << ' ' << t;
    out << '\n';
  }
  out << "\nANOVA (partial sum of squares, type III)\n";
  out << "Source        Sum of Squares   df   Mean Square   F-value   p-value\n";
  print_row(out, "Model", a.model, a.model.p && *a.model.p < 0.05 ? "significant" : "not significant");
  for (const auto& t : a.terms) print_row(out, "  " + t.source, t);
  print_row(out, "Residual", a.residual);
  if (a.lack_of_fit) {
    print_row(out, "  Lack of Fit", a.lack_of_fit->lack_of_fit,
              a.lack_of_fit->lack_of_fit.p && *a.lack_of_fit->lack_of_fit.p < 0.05 ? "significant" : "not significant");
    print_row(out, "  Pure Error", a.lack_of_fit->pure_error);
  }
  print_row(out, "Cor Total", a.total);
  out << '\n'
      << fmt("Std. Dev. %10.4f", a.std_dev) << fmt("     R-squared       %8.4f\n", a.r2)
      << fmt("Mean      %10.4f", a.mean) << fmt("     Adj R-squared   %8.4f\n", a.adj_r2)
      << fmt("C.V. %%    %10.2f", a.cv_percent)
      << (a.pred_r2 ? fmt("     Pred R-squared  %8.4f\n", *a.pred_r2) : std::string("     Pred R-squared       n/a\n"))
      << (a.press ? fmt("PRESS     %10.4f", *a.press) : std::string("PRESS            n/a"))
      << fmt("     Adeq Precision  %8.3f\n", a.adeq_precision);
  out << "\nCoefficients (coded units)\n";
  out << "Term            Estimate   Std Error     95% CI low    95% CI high     VIF\n";
  for (const auto& c : fit.coefficients)
    out << fmt("%-12s", c.name.c_str()) << fmt("%12.4f", c.estimate) << fmt("%12.4f", c.std_error)
        << fmt("%15.4f", c.ci95_low) << fmt("%15.4f", c.ci95_high) << fmt("%8.3f", c.vif) << '\n';
}

void print_diagnosis(std::ostream& out, const doe::Diagnosis& d) {
  out << "\nResidual diagnosis (candidate terms by partial F, Bonferroni-adjusted p)\n";
  for (std::size_t r = 0; r < d.rounds.size(); ++r) {
    const auto& round = d.rounds[r];
    out << "  round " << r + 1 << ": " << round.candidates.size() << " estimable candidates; best:";
    for (std::size_t c = 0; c < std::min<std::size_t>(3, round.candidates.size()); ++c) {
      const auto& k = round.candidates[c];
      out << ' ' << k.term << fmt(" (F %.2f,", k.F) << " p_adj " << p_text(k.p_adjusted) << ")";
      if (!k.aliases.empty()) {
        out << " [aliased with";
        for (const auto& a : k.aliases) out << ' ' << a;
        out << ']';
      }
    }
    out << (round.added ? " -> added " + *round.added : std::string(" -> nothing significant")) << '\n';
  }
  out << fmt("  RMSE %.4f", d.before.rmse) << fmt(" -> %.4f", d.after.rmse);
  if (d.before.press && d.after.press) out << fmt("; PRESS %.4f", *d.before.press) << fmt(" -> %.4f", *d.after.press);
  if (d.before.lack_of_fit_p && d.after.lack_of_fit_p)
    out << fmt("; lack-of-fit p %.4f", *d.before.lack_of_fit_p) << fmt(" -> %.4f", *d.after.lack_of_fit_p);
  out << '\n';
}

void print_solutions(std::ostream& out, const doe::TargetSolveResult& r, const std::vector<std::string>& names,
                     const std::vector<doe::Factor>& levels, double target) {
  out << "\nSolutions for response = " << target << fmt(" (model range over the design: %.3f", r.predicted_min)
      << fmt(" .. %.3f)\n", r.predicted_max);
  if (!r.reachable) {
    out << "  target not reachable inside the design region\n";
    return;
  }
  out << "  #";
  for (const auto& n : names) out << fmt("%12s", n.c_str());
  out << "   predicted    95% prediction interval   distance\n";
  for (std::size_t i = 0; i < r.solutions.size(); ++i) {
    const auto& s = r.solutions[i];
    out << fmt("%3d", static_cast<int>(i + 1));
    for (Eigen::Index c = 0; c < s.coded.size(); ++c)
      out << fmt("%12.4f", levels.empty() ? s.coded(c) : levels[static_cast<std::size_t>(c)].to_natural(s.coded(c)));
    out << fmt("%12.3f", s.predicted) << fmt("    [%8.3f,", s.pi_low) << fmt(" %8.3f]", s.pi_high)
        << fmt("%16.3f", s.distance_to_center) << '\n';
  }
  out << (levels.empty() ? "  (factor values in coded units)\n" : "  (factor values in natural units)\n");
}

}  // namespace soilcal::service
