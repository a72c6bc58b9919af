// Prints the quadratic fit of a Box-Behnken table and its solutions for a target as hex floats:
// the bits a campaign's surface stage hands to its verification runs. bench/reproducibility.sh
// compares them between builds for different ISAs (docs/REPRODUCIBILITY.md).
//
// usage: soilcal_bench_doe_bits RUNS.csv [TARGET]   (RUNS.csv: coded factors and aor_deg)
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include "doe/csv_table.hpp"
#include "doe/solve_target.hpp"
#include "doe/term.hpp"
using namespace soilcal::doe;
int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: soilcal_bench_doe_bits RUNS.csv [TARGET]\n");
    return 2;
  }
  std::ifstream in(argv[1]);
  const Dataset d = dataset_from_csv(parse_csv(in), "aor_deg");
  const Fit fit = fit_least_squares(d, model_terms("quadratic", d.factor_names));
  for (int i = 0; i < fit.beta.size(); ++i) std::printf("beta[%d] = %a\n", i, fit.beta[i]);
  std::printf("rss = %a\n", fit.rss);
  const auto k = static_cast<Eigen::Index>(d.factor_names.size());
  const Eigen::VectorXd lo = Eigen::VectorXd::Constant(k, -1), hi = Eigen::VectorXd::Constant(k, 1);
  const auto solved = solve_for_target(fit, lo, hi, argc > 2 ? std::atof(argv[2]) : 44.32);
  for (const auto& x : solved.solutions) {
    std::printf("solution");
    for (Eigen::Index i = 0; i < k; ++i) std::printf(" %a", x.coded[i]);
    std::printf(" pi %a %a\n", x.pi_low, x.pi_high);
  }
}
