#include "doe/term.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace soilcal::doe {

int Term::order() const { return std::accumulate(exponents.begin(), exponents.end(), 0); }

bool Term::contains(const Term& other) const {
  if (other.exponents.size() != exponents.size() || other == *this) return false;
  for (std::size_t j = 0; j < exponents.size(); ++j)
    if (other.exponents[j] > exponents[j]) return false;
  return true;
}

double Term::evaluate(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  double v = 1.0;
  for (std::size_t j = 0; j < exponents.size(); ++j)
    for (int e = 0; e < exponents[j]; ++e) v *= x(static_cast<Eigen::Index>(j));
  return v;
}

double Term::derivative(const Eigen::Ref<const Eigen::VectorXd>& x, int j) const {
  const int ej = exponents[static_cast<std::size_t>(j)];
  if (ej == 0) return 0.0;
  Term reduced = *this;
  reduced.exponents[static_cast<std::size_t>(j)] -= 1;
  return ej * reduced.evaluate(x);
}

std::string Term::name(const std::vector<std::string>& factor_names) const {
  std::string out;
  for (std::size_t j = 0; j < exponents.size(); ++j) {
    if (exponents[j] == 0) continue;
    if (!out.empty()) out += '*';
    out += factor_names[j];
    if (exponents[j] > 1) out += '^' + std::to_string(exponents[j]);
  }
  return out.empty() ? "intercept" : out;
}

Term parse_term(const std::string& raw, const std::vector<std::string>& factor_names) {
  std::string name;
  std::remove_copy_if(raw.begin(), raw.end(), std::back_inserter(name),
                      [](unsigned char c) { return std::isspace(c); });
  Term t{std::vector<int>(factor_names.size(), 0)};
  if (name == "1" || name == "intercept") return t;
  std::stringstream parts(name);
  std::string part;
  while (std::getline(parts, part, '*')) {
    int power = 1;
    const auto caret = part.find('^');
    std::string factor = part.substr(0, caret);
    if (caret != std::string::npos) {
      const std::string p = part.substr(caret + 1);
      if (p.empty() || !std::all_of(p.begin(), p.end(), ::isdigit) || std::stoi(p) < 1 || std::stoi(p) > 9)
        throw std::invalid_argument("term '" + raw + "': power must be an integer 1..9");
      power = std::stoi(p);
    }
    const auto it = std::find(factor_names.begin(), factor_names.end(), factor);
    if (it == factor_names.end()) throw std::invalid_argument("term '" + raw + "': unknown factor '" + factor + "'");
    t.exponents[static_cast<std::size_t>(it - factor_names.begin())] += power;
  }
  return t;
}

std::vector<Term> all_terms_up_to(int k, int max_order) {
  std::vector<Term> out;
  // Enumerate exponent vectors of each total degree in lexicographic order (A before B).
  for (int order = 1; order <= max_order; ++order) {
    std::vector<int> e(static_cast<std::size_t>(k), 0);
    auto recurse = [&](auto&& self, int j, int left) -> void {
      if (j == k - 1) {
        e[static_cast<std::size_t>(j)] = left;
        out.push_back(Term{e});
        return;
      }
      for (int p = left; p >= 0; --p) {
        e[static_cast<std::size_t>(j)] = p;
        self(self, j + 1, left - p);
      }
    };
    recurse(recurse, 0, order);
  }
  // Within a degree, list interactions before pure powers as Design-Expert does (AB before A^2).
  std::stable_sort(out.begin(), out.end(), [](const Term& a, const Term& b) {
    if (a.order() != b.order()) return a.order() < b.order();
    const int ma = *std::max_element(a.exponents.begin(), a.exponents.end());
    const int mb = *std::max_element(b.exponents.begin(), b.exponents.end());
    return ma < mb;
  });
  return out;
}

std::vector<Term> model_terms(const std::string& model, const std::vector<std::string>& factor_names) {
  const int k = static_cast<int>(factor_names.size());
  std::vector<Term> terms{Term{std::vector<int>(factor_names.size(), 0)}};
  auto append_if = [&](int max_order, auto keep) {
    for (const Term& t : all_terms_up_to(k, max_order))
      if (keep(t)) terms.push_back(t);
  };
  auto max_power = [](const Term& t) { return *std::max_element(t.exponents.begin(), t.exponents.end()); };
  if (model == "mean") return terms;
  if (model == "linear") append_if(1, [](const Term&) { return true; });
  else if (model == "2fi") append_if(2, [&](const Term& t) { return max_power(t) == 1; });
  else if (model == "pure_quadratic") append_if(2, [&](const Term& t) { return t.order() == 1 || max_power(t) == 2; });
  else if (model == "quadratic") append_if(2, [](const Term&) { return true; });
  else if (model == "cubic") append_if(3, [](const Term&) { return true; });
  else {
    std::stringstream parts(model);
    std::string part;
    while (std::getline(parts, part, '+')) {
      const Term t = parse_term(part, factor_names);
      if (t.is_intercept()) continue;
      if (std::find(terms.begin(), terms.end(), t) != terms.end())
        throw std::invalid_argument("model: term '" + part + "' appears twice");
      terms.push_back(t);
    }
    if (terms.size() == 1)
      throw std::invalid_argument(
          "model '" + model + "': expected mean, linear, 2fi, pure_quadratic, quadratic, cubic or terms like A+B+A*B");
  }
  return terms;
}

Eigen::MatrixXd model_matrix(const Eigen::MatrixXd& x, const std::vector<Term>& terms) {
  Eigen::MatrixXd m(x.rows(), static_cast<Eigen::Index>(terms.size()));
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    const Eigen::VectorXd row = x.row(i).transpose();
    for (std::size_t c = 0; c < terms.size(); ++c) m(i, static_cast<Eigen::Index>(c)) = terms[c].evaluate(row);
  }
  return m;
}

}  // namespace soilcal::doe
