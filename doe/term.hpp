#pragma once
/// Polynomial model terms: a term is a product of factor powers, named "A", "A*B", "A^2", "A^2*B".

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace soilcal::doe {

/// A monomial prod_j x_j^exponents[j] over a fixed list of factors. The intercept has all zeros.
struct Term {
  std::vector<int> exponents;

  int order() const;  ///< total degree (0 for the intercept)
  bool is_intercept() const { return order() == 0; }
  /// True if `other` divides this term (A divides A*B and A^2; A*B divides A^2*B): the
  /// hierarchy rule keeps `other` in a model while this term is in it.
  bool contains(const Term& other) const;
  double evaluate(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// d term / d x_j at x.
  double derivative(const Eigen::Ref<const Eigen::VectorXd>& x, int j) const;
  std::string name(const std::vector<std::string>& factor_names) const;
  bool operator==(const Term&) const = default;
};

/// Parses a term name against factor names ("A^2*B"; "1" or "intercept" is the intercept).
/// Throws std::invalid_argument naming an unknown factor or a malformed power.
Term parse_term(const std::string& name, const std::vector<std::string>& factor_names);

/// The named model orders of rsm / Design-Expert, over k factors, intercept first:
/// "mean", "linear", "2fi" (linear + two-factor interactions), "pure_quadratic"
/// (linear + squares), "quadratic" (full second order), "cubic" (full third order).
/// Anything else is read as a list of term names joined by '+' ("A+B+A*B+A^2").
std::vector<Term> model_terms(const std::string& model, const std::vector<std::string>& factor_names);

/// Every monomial of total degree 1..max_order over k factors, in graded order.
std::vector<Term> all_terms_up_to(int k, int max_order);

/// Model matrix: one column per term evaluated at each row of `x` (runs x factors).
Eigen::MatrixXd model_matrix(const Eigen::MatrixXd& x, const std::vector<Term>& terms);

}  // namespace soilcal::doe
