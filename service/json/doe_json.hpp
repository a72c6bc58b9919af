#pragma once
/// JSON views of doe/ results (the edge of the system: doe/ itself knows no JSON).

#include <nlohmann/json.hpp>

#include "doe/anova.hpp"
#include "doe/design.hpp"
#include "doe/solve_target.hpp"
#include "doe/steepest_path.hpp"
#include "doe/term_diagnosis.hpp"

namespace soilcal::service {

nlohmann::json design_to_json(const doe::Design& design, const std::vector<doe::Factor>& factors);
/// The analysis object of `soilcal doe analyze --json`: terms, model, residual, lack_of_fit,
/// pure_error, total, r2, adj_r2, pred_r2, press, cv_percent, adeq_precision, ...
nlohmann::json analysis_to_json(const doe::Fit& fit, const doe::Anova& anova);
nlohmann::json diagnosis_to_json(const doe::Diagnosis& diagnosis);
/// Solutions with x in coded units, and in natural units when `factors` is not empty.
nlohmann::json solutions_to_json(const doe::TargetSolveResult& result, const std::vector<std::string>& names,
                                 const std::vector<doe::Factor>& factors);
nlohmann::json path_to_json(const doe::SteepestPath& path, const std::vector<std::string>& names);

}  // namespace soilcal::service
