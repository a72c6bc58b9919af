#pragma once
/// Human-readable ANOVA, diagnosis and solution tables, laid out like Design-Expert's.

#include <ostream>

#include "doe/anova.hpp"
#include "doe/factor.hpp"
#include "doe/solve_target.hpp"
#include "doe/term_diagnosis.hpp"

namespace soilcal::service {

void print_anova_report(std::ostream& out, const doe::Dataset& data, const doe::Fit& fit, const doe::Anova& anova,
                        const std::vector<std::string>& removed_terms);
void print_diagnosis(std::ostream& out, const doe::Diagnosis& diagnosis);
void print_solutions(std::ostream& out, const doe::TargetSolveResult& result, const std::vector<std::string>& names,
                     const std::vector<doe::Factor>& levels, double target);

}  // namespace soilcal::service
