#include "doe/backward_elimination.hpp"

#include <algorithm>
#include <stdexcept>

namespace soilcal::doe {

EliminationResult backward_eliminate(const Dataset& data, std::vector<Term> terms, double alpha_out) {
  if (!(alpha_out > 0 && alpha_out < 1)) throw std::invalid_argument("backward_eliminate: alpha_out must be in (0, 1)");
  EliminationResult r{{}, {}, fit_least_squares(data, terms)};
  terms = r.fit.terms;  // aliased terms are already gone
  for (;;) {
    int worst = -1;
    double worst_p = alpha_out;
    for (std::size_t c = 0; c < terms.size(); ++c) {
      if (terms[c].is_intercept()) continue;
      const bool needed = std::any_of(terms.begin(), terms.end(), [&](const Term& t) { return t.contains(terms[c]); });
      const double p = r.fit.coefficients[c].p;
      if (!needed && p > worst_p) {
        worst_p = p;
        worst = static_cast<int>(c);
      }
    }
    if (worst < 0) break;
    r.removed.push_back(terms[static_cast<std::size_t>(worst)].name(data.factor_names));
    terms.erase(terms.begin() + worst);
    r.fit = fit_least_squares(data, terms);
  }
  r.terms = terms;
  return r;
}

}  // namespace soilcal::doe
