#include "doe/minimise_1d.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace soilcal::doe {

double minimise_1d(const std::function<double(double)>& f, const std::function<double(double)>& g, double lo, double hi,
                   bool& feasible) {
  constexpr int grid = 400;
  double best_x = lo, best_f = std::numeric_limits<double>::infinity();
  feasible = false;
  for (int i = 0; i <= grid; ++i) {
    const double x = lo + (hi - lo) * i / grid;
    if (g(x) <= 0 && f(x) < best_f) best_f = f(x), best_x = x, feasible = true;
  }
  if (!feasible) {
    bool ignored = false;
    return minimise_1d(
        f, [](double) { return -1.0; }, lo, hi, ignored);
  }
  if (hi <= lo) return best_x;
  struct Data {
    const std::function<double(double)>* f;
    const std::function<double(double)>* g;
  } data{&f, &g};
  nlopt::opt opt(nlopt::LN_COBYLA, 1);
  const double step = (hi - lo) / grid;
  opt.set_lower_bounds(std::max(lo, best_x - step));
  opt.set_upper_bounds(std::min(hi, best_x + step));
  opt.set_min_objective(
      [](const std::vector<double>& x, std::vector<double>&, void* d) { return (*static_cast<Data*>(d)->f)(x[0]); },
      &data);
  opt.add_inequality_constraint(
      [](const std::vector<double>& x, std::vector<double>&, void* d) { return (*static_cast<Data*>(d)->g)(x[0]); },
      &data, 1e-9);
  opt.set_xtol_abs(1e-9 * std::max(1.0, std::abs(hi - lo)));
  opt.set_maxeval(200);
  std::vector<double> x{best_x};
  double fx = best_f;
  try {
    opt.optimize(x, fx);
  } catch (const std::exception&) {
    return best_x;  // a failed polish keeps the grid optimum
  }
  return (g(x[0]) <= 1e-9 && fx <= best_f) ? x[0] : best_x;
}

double minimise_1d(const std::function<double(double)>& f, double lo, double hi) {
  bool feasible = false;
  return minimise_1d(
      f, [](double) { return -1.0; }, lo, hi, feasible);
}

}  // namespace soilcal::doe
