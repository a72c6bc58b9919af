#pragma once
/// A one-dimensional minimum on a bounded range, for profiles that may have several local minima
/// or only be piecewise smooth (the effect solve's interpolated curves, a scatter model's shape).

#include <functional>

namespace soilcal::doe {

/// Minimises f over [lo, hi] subject to g(x) <= 0: a grid for the global picture (the
/// interpolated curves are only piecewise smooth), then NLopt COBYLA from the best feasible
/// grid point. Returns the best x; `feasible` says whether g <= 0 could be met at all. When it
/// cannot, the constraint is dropped and f alone decides: f weighs the AoR already, while the
/// point nearest to meeting g would ignore every shear level (a hidden friction of 0.1 was
/// recalibrated to its range's end, 0.05, so).
double minimise_1d(const std::function<double(double)>& f, const std::function<double(double)>& g, double lo, double hi,
                   bool& feasible);

/// The same without a constraint.
double minimise_1d(const std::function<double(double)>& f, double lo, double hi);

}  // namespace soilcal::doe
