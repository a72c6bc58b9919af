#include "doe/term_diagnosis.hpp"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <stdexcept>

#include "doe/anova.hpp"

namespace soilcal::doe {
namespace {

ModelQuality quality(const Dataset& data, const Fit& fit) {
  const Anova a = anova(data, fit);
  ModelQuality q{a.rmse, a.press, std::nullopt};
  if (a.lack_of_fit && a.lack_of_fit->lack_of_fit.p) q.lack_of_fit_p = a.lack_of_fit->lack_of_fit.p;
  return q;
}

}  // namespace

Diagnosis diagnose_terms(const Dataset& data, const std::vector<Term>& model, const DiagnosisOptions& opt) {
  if (!(opt.alpha > 0 && opt.alpha < 1)) throw std::invalid_argument("diagnose_terms: alpha must be in (0, 1)");
  if (opt.max_order < 1 || opt.max_order > 4) throw std::invalid_argument("diagnose_terms: max_order must be 1..4");
  const int k = static_cast<int>(data.factor_names.size());
  Fit fit = fit_least_squares(data, model);
  Diagnosis d;
  d.before = quality(data, fit);
  std::vector<Term> terms = fit.terms;
  // Columns no declared term uses are held-out factors: candidates, but a new hypothesis.
  std::vector<bool> used(static_cast<std::size_t>(k), false);
  for (const Term& t : terms)
    for (int j = 0; j < k; ++j)
      used[static_cast<std::size_t>(j)] =
          used[static_cast<std::size_t>(j)] || t.exponents[static_cast<std::size_t>(j)] > 0;

  for (int round = 0; round < opt.max_added; ++round) {
    DiagnosisRound r;
    // Columns of the current model, to project candidates onto its orthogonal complement.
    const Eigen::MatrixXd X = model_matrix(data.x, terms);
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(X);
    auto residualized = [&](const Term& t) {
      const Eigen::VectorXd c = model_matrix(data.x, {t}).col(0);
      return Eigen::VectorXd(c - X * qr.solve(c));
    };
    struct Tested {
      Term term;
      CandidateTest test;
      Eigen::VectorXd direction;
      int held_out = 0;
    };
    std::vector<Tested> tests;
    for (const Term& cand : all_terms_up_to(k, opt.max_order)) {
      if (std::find(terms.begin(), terms.end(), cand) != terms.end()) continue;
      if (static_cast<int>(terms.size()) + 1 + opt.min_df_residual > fit.n) continue;
      std::vector<Term> grown = terms;
      grown.push_back(cand);
      const Fit g = fit_least_squares(data, grown);
      if (!g.aliased_terms.empty() || g.df_residual < opt.min_df_residual) continue;  // not estimable here
      Tested t{cand, CandidateTest{cand.name(data.factor_names)}, residualized(cand).normalized(), 0};
      for (int j = 0; j < k; ++j)
        t.held_out += cand.exponents[static_cast<std::size_t>(j)] > 0 && !used[static_cast<std::size_t>(j)];
      t.test.F = (fit.rss - g.rss) / g.sigma2;
      t.test.p = gsl_cdf_fdist_Q(std::max(0.0, t.test.F), 1, g.df_residual);
      tests.push_back(std::move(t));
    }
    // Merge candidates the design cannot separate into one alias group, keeping the simplest
    // explanation: fewest held-out columns, then lowest order, then model order.
    std::stable_sort(tests.begin(), tests.end(), [](const Tested& a, const Tested& b) {
      return std::pair(a.held_out, a.term.order()) < std::pair(b.held_out, b.term.order());
    });
    std::vector<Tested> groups;
    for (auto& t : tests) {
      auto same = std::find_if(groups.begin(), groups.end(),
                               [&](const Tested& g) { return std::abs(g.direction.dot(t.direction)) > 1.0 - 1e-9; });
      if (same != groups.end()) same->test.aliases.push_back(t.test.term);
      else groups.push_back(std::move(t));
    }
    tests = std::move(groups);
    // Bonferroni: with m candidates tested, the best one must beat alpha / m.
    for (auto& t : tests) t.test.p_adjusted = std::min(1.0, t.test.p * static_cast<double>(tests.size()));
    std::stable_sort(tests.begin(), tests.end(), [](const Tested& a, const Tested& b) { return a.test.F > b.test.F; });
    for (const auto& t : tests) r.candidates.push_back(t.test);
    if (!tests.empty() && tests.front().test.p_adjusted < opt.alpha) {
      terms.push_back(tests.front().term);
      fit = fit_least_squares(data, terms);
      r.added = tests.front().test.term;
      d.added_terms.push_back(*r.added);
    }
    d.rounds.push_back(r);
    if (!r.added) break;
  }
  d.after = quality(data, fit);
  d.terms = terms;
  return d;
}

}  // namespace soilcal::doe
