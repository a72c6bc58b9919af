#pragma once
/// Backward elimination of non-significant terms that keeps the model hierarchical.

#include <string>
#include <vector>

#include "doe/least_squares.hpp"

namespace soilcal::doe {

struct EliminationResult {
  std::vector<Term> terms;           ///< the reduced model
  std::vector<std::string> removed;  ///< in the order removed
  Fit fit;                           ///< of the reduced model
};

/// Repeatedly drops the term with the largest p-value above `alpha_out` (Design-Expert's default
/// 0.1) among the terms no other model term contains (A stays while A*B or A^2 is in the model).
EliminationResult backward_eliminate(const Dataset& data, std::vector<Term> terms, double alpha_out = 0.1);

}  // namespace soilcal::doe
