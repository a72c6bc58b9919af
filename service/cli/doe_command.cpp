#include "service/cli/doe_command.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <stdexcept>

#include "doe/backward_elimination.hpp"
#include "doe/csv_table.hpp"
#include "doe/designs/box_behnken.hpp"
#include "doe/designs/central_composite.hpp"
#include "doe/designs/factorial.hpp"
#include "doe/designs/plackett_burman.hpp"
#include "service/cli/anova_report.hpp"
#include "service/cli/arguments.hpp"
#include "service/json/doe_json.hpp"

namespace soilcal::service {
namespace {

const char* kUsage =
    "usage:\n"
    "  soilcal doe design pb|bb|ccd-face|ccd-rotatable|ff2|ff3 --factors N:LOW:HIGH[,...]\n"
    "                     [--runs 8|12|16|20|24] [--center N] [--seed S] [--json]\n"
    "  soilcal doe analyze FILE.csv [--model linear|2fi|quadratic|cubic|A+B+A*B] [--response NAME]\n"
    "                     [--factors A,B,C] [--levels N:LOW:HIGH,...] [--reduce ALPHA] [--skip-center]\n"
    "                     [--diagnose] [--target Y] [--json]\n"
    "  soilcal doe path FILE.csv --target Y [--moving A,B] [--step S] [--steps N]\n"
    "                     [--rule proportional|sign] [--levels N:LOW:HIGH,...] [--json]\n"
    "  design: a design in natural units as CSV (or JSON); analyze: the fit and ANOVA of a CSV of\n"
    "  runs (factor columns and a response column, e.g. GET .../stages/pb.csv); path: the steepest\n"
    "  ascent/descent path of a first-order fit towards a target\n"
    "  -h, --help after a command for its options alone\n";

const char* kDesignUsage =
    "usage: soilcal doe design pb|bb|ccd-face|ccd-rotatable|ff2|ff3 --factors N:LOW:HIGH[,...] [options]\n"
    "  pb: Plackett-Burman, bb: Box-Behnken, ccd-*: central composite, ff2/ff3: full factorial\n"
    "  --factors N:LOW:HIGH,...   factor names and natural ranges (required)\n"
    "  --runs 8|12|16|20|24       runs of a Plackett-Burman design (default 12)\n"
    "  --center N                 centre points (default: the design's usual number)\n"
    "  --seed S                   randomize the run order with this seed\n"
    "  --json                     JSON instead of CSV\n";

const char* kAnalyzeUsage =
    "usage: soilcal doe analyze FILE.csv [options]\n"
    "  least-squares fit and ANOVA of the runs in FILE.csv (one column per factor and a response)\n"
    "  A stage CSV of the service is read as it is: rows whose status is not 'done' are skipped;\n"
    "  run_id, point, replicate, seed, status and the natural-unit columns ('A: name') are not factors.\n"
    "  Its stored ANOVA: pb: --model linear --skip-center --response aor_deg; bb: --response aor_deg\n"
    "  --model linear|2fi|quadratic|cubic|A+B+A*B   model terms (default quadratic)\n"
    "  --response NAME            response column (default y)\n"
    "  --factors A,B,C            factor columns (default: every other non-bookkeeping column)\n"
    "  --skip-center              leave out centre runs (every factor 0), as a screening fit does\n"
    "  --levels N:LOW:HIGH,...    natural ranges, to report solutions in natural units\n"
    "  --reduce ALPHA             backward elimination of terms with p > ALPHA\n"
    "  --diagnose                 which term the model lacks (partial F of omitted terms)\n"
    "  --target Y                 factor settings inside the design's region that predict Y\n"
    "  --json                     JSON instead of the report\n";

const char* kPathUsage =
    "usage: soilcal doe path FILE.csv --target Y [options]\n"
    "  the path of steepest ascent/descent of a first-order fit of FILE.csv towards Y\n"
    "  --moving A,B               factors that move (default all)\n"
    "  --step S                   step in coded units (default 0.5)\n"
    "  --steps N                  number of steps (default 5)\n"
    "  --rule proportional|sign   step each factor by its coefficient or its sign only\n"
    "  --levels N:LOW:HIGH,...    natural ranges (default: coded -1..1)\n"
    "  --response NAME, --factors A,B   columns, as for analyze\n"
    "  --json                     JSON instead of the table\n";

std::vector<std::string> split_names(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const auto comma = s.find(',', start);
    const std::string item = s.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!item.empty()) out.push_back(item);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::vector<std::string> names_of(const std::vector<doe::Factor>& factors) {
  std::vector<std::string> n;
  for (const auto& f : factors) n.push_back(f.name);
  return n;
}

int design(const std::vector<std::string>& argv, std::ostream& out) {
  const Arguments args(argv, {"factors", "runs", "center", "seed"}, {"json"}, kDesignUsage);
  if (args.positionals().size() != 1) throw std::invalid_argument(std::string("doe design: which design?\n") + kUsage);
  const std::string kind = args.positionals()[0];
  if (!args.value("factors"))
    throw std::invalid_argument("doe design: --factors is required (e.g. D:0.45:0.75,E:0.15:0.25)");
  const auto factors = doe::parse_factor_list(*args.value("factors"));
  const auto names = names_of(factors);
  const int center = static_cast<int>(args.integer("center", -1, 0, 100));
  doe::Design d;
  if (kind == "pb")
    d = doe::plackett_burman(names, static_cast<int>(args.integer("runs", 12, 8, 24)), std::max(center, 0));
  else if (kind == "bb") d = center >= 0 ? doe::box_behnken(names, center) : doe::box_behnken(names);
  else if (kind == "ccd-face")
    d = doe::central_composite(names, doe::CcdAlpha::face_centered, center >= 0 ? center : 6);
  else if (kind == "ccd-rotatable")
    d = doe::central_composite(names, doe::CcdAlpha::rotatable, center >= 0 ? center : 6);
  else if (kind == "ff2") d = doe::full_factorial_2level(names, std::max(center, 0));
  else if (kind == "ff3") d = doe::full_factorial_3level(names);
  else
    throw std::invalid_argument("doe design: unknown design '" + kind +
                                "' (allowed: pb, bb, ccd-face, ccd-rotatable, ff2, ff3)");
  if (args.value("seed")) doe::randomize_run_order(d, static_cast<std::uint64_t>(args.integer("seed", 0, 0, 1L << 62)));
  if (args.has("json")) out << design_to_json(d, factors).dump(2) << '\n';
  else out << doe::to_csv(d, factors);
  return 0;
}

// Columns of a stage CSV (GET .../stages/{stage}.csv, service/pipeline/stage_csv.hpp) that are
// not factors: the run's keys, and the factors in natural units ("A: poisson_ratio") kept there
// for Design-Expert (the fit is in coded units, the symbol columns).
bool is_stage_bookkeeping_column(const std::string& name) {
  return name == "run_id" || name == "point" || name == "replicate" || name == "seed" || name == "status" ||
         name.find(':') != std::string::npos;
}

bool is_zero(const std::string& cell) {
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  return !cell.empty() && *end == '\0' && v == 0.0;
}

// Rows not fitted: runs that did not finish (a status column other than "done") and, when
// asked, centre runs (every factor 0), which a screening's main-effects fit leaves out.
struct RowsLeftOut {
  int not_done = 0, center = 0;
};

doe::Dataset read_dataset(const std::string& path, const Arguments& args, RowsLeftOut* left_out = nullptr) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot read '" + path + "'");
  doe::CsvTable table = doe::parse_csv(in);
  const std::string response = args.value_or("response", "y");
  std::vector<std::string> factors;
  if (args.value("factors")) factors = split_names(*args.value("factors"));
  if (factors.empty())
    for (const auto& c : table.columns)
      if (c != response && !doe::is_bookkeeping_column(c) && !is_stage_bookkeeping_column(c)) factors.push_back(c);
  if (factors.empty()) throw std::invalid_argument("csv: no factor columns besides '" + response + "'");
  // Column indices; a missing factor column is reported by dataset_from_csv.
  auto column = [&](const std::string& name) {
    const auto at = std::find(table.columns.begin(), table.columns.end(), name);
    return static_cast<std::size_t>(at - table.columns.begin());
  };
  const std::size_t status = column("status");
  std::vector<std::size_t> factor_columns;
  for (const auto& f : factors)
    if (column(f) < table.columns.size()) factor_columns.push_back(column(f));
  const bool skip_center = args.has("skip-center");
  RowsLeftOut dropped;
  std::erase_if(table.cells, [&](const std::vector<std::string>& row) {
    if (status < row.size() && row[status] != "done") return ++dropped.not_done, true;
    const bool center =
        std::all_of(factor_columns.begin(), factor_columns.end(), [&](std::size_t c) { return is_zero(row[c]); });
    if (skip_center && center) return ++dropped.center, true;
    return false;
  });
  if (left_out) *left_out = dropped;
  return doe::dataset_from_csv(table, response, factors);
}

// --levels gives natural ranges for some or all factors, to report solutions in natural units.
std::vector<doe::Factor> levels_for(const doe::Dataset& d, const Arguments& args) {
  if (!args.value("levels")) return {};
  const auto given = doe::parse_factor_list(*args.value("levels"));
  std::vector<doe::Factor> ordered;
  for (const auto& name : d.factor_names) {
    const auto it = std::find_if(given.begin(), given.end(), [&](const doe::Factor& f) { return f.name == name; });
    if (it == given.end()) throw std::invalid_argument("--levels: no range for factor '" + name + "'");
    ordered.push_back(*it);
  }
  return ordered;
}

int analyze(const std::vector<std::string>& argv, std::ostream& out) {
  const Arguments args(argv, {"model", "response", "factors", "target", "levels", "reduce"},
                       {"diagnose", "json", "skip-center"}, kAnalyzeUsage);
  if (args.positionals().size() != 1)
    throw std::invalid_argument(std::string("doe analyze: one CSV file expected\n") + kUsage);
  RowsLeftOut left_out;
  const doe::Dataset data = read_dataset(args.positionals()[0], args, &left_out);
  const auto levels = levels_for(data, args);
  const std::string model = args.value_or("model", "quadratic");
  std::vector<doe::Term> terms = doe::model_terms(model, data.factor_names);
  std::vector<std::string> removed;
  if (args.value("reduce")) {
    const auto reduced = doe::backward_eliminate(data, terms, args.number("reduce", 0.1, 1e-6, 0.5));
    terms = reduced.terms;
    removed = reduced.removed;
  }
  const doe::Fit fit = doe::fit_least_squares(data, terms);
  const doe::Anova anova = doe::anova(data, fit);

  nlohmann::json j = analysis_to_json(fit, anova);
  j["response"] = data.response_name;
  j["model_name"] = model;
  j["runs_left_out"] = {{"not_done", left_out.not_done}, {"center", left_out.center}};
  if (args.value("reduce")) j["removed_terms"] = removed;
  std::optional<doe::Diagnosis> diagnosis;
  if (args.has("diagnose")) {
    diagnosis = doe::diagnose_terms(data, terms);
    j["diagnosis"] = diagnosis_to_json(*diagnosis);
  }
  std::optional<doe::TargetSolveResult> solved;
  if (args.value("target")) {
    const double target = args.number("target", 0, -1e300, 1e300);
    // The design's region: each factor's observed range in the data.
    const Eigen::VectorXd lo = data.x.colwise().minCoeff().transpose(), hi = data.x.colwise().maxCoeff().transpose();
    solved = doe::solve_for_target(fit, lo, hi, target);
    j["target"] = target;
    j["target_reachable"] = solved->reachable;
    j["predicted_range"] = {solved->predicted_min, solved->predicted_max};
    j["solutions"] = solutions_to_json(*solved, data.factor_names, levels);
  }
  if (args.has("json")) {
    out << j.dump(2) << '\n';
  } else {
    if (left_out.not_done + left_out.center > 0)
      out << "Left out: " << left_out.not_done << " runs not done, " << left_out.center << " centre runs\n";
    print_anova_report(out, data, fit, anova, removed);
    if (diagnosis) print_diagnosis(out, *diagnosis);
    if (solved) print_solutions(out, *solved, data.factor_names, levels, j["target"].get<double>());
  }
  return 0;
}

int path(const std::vector<std::string>& argv, std::ostream& out) {
  const Arguments args(argv, {"response", "factors", "target", "levels", "moving", "step", "steps", "rule"}, {"json"},
                       kPathUsage);
  if (args.positionals().size() != 1)
    throw std::invalid_argument(std::string("doe path: one CSV file expected\n") + kUsage);
  if (!args.value("target")) throw std::invalid_argument("doe path: --target is required");
  const doe::Dataset data = read_dataset(args.positionals()[0], args);
  std::vector<doe::Factor> levels = levels_for(data, args);
  if (levels.empty())
    for (const auto& n : data.factor_names) levels.push_back({n, -1, 1});
  const doe::Fit fit = doe::fit_least_squares(data, doe::model_terms("linear", data.factor_names));
  doe::SteepestPathOptions opt;
  opt.step_coded = args.number("step", 0.5, 1e-6, 10);
  opt.steps = static_cast<int>(args.integer("steps", 5, 2, 100));
  const std::string rule = args.value_or("rule", "proportional");
  if (rule != "proportional" && rule != "sign") throw std::invalid_argument("--rule must be proportional or sign");
  opt.rule = rule == "sign" ? doe::StepRule::sign_only : doe::StepRule::proportional;
  if (args.value("moving")) opt.moving = split_names(*args.value("moving"));
  const auto p = doe::steepest_path(fit, levels, args.number("target", 0, -1e300, 1e300), opt);
  const nlohmann::json j = path_to_json(p, data.factor_names);
  if (args.has("json")) {
    out << j.dump(2) << '\n';
    return 0;
  }
  out << "Path of steepest " << j["direction"].get<std::string>() << " (first-order fit, natural units)\n";
  out << std::setw(5) << "step";
  for (const auto& n : data.factor_names) out << std::setw(12) << n;
  out << std::setw(12) << "predicted" << '\n';
  for (const auto& pt : p.points) {
    out << std::setw(5) << pt.step;
    for (Eigen::Index c = 0; c < pt.natural.size(); ++c) out << std::setw(12) << std::setprecision(5) << pt.natural(c);
    out << std::setw(12) << std::setprecision(5) << pt.predicted << (pt.clipped ? "  (clipped)" : "") << '\n';
  }
  return 0;
}

}  // namespace

int run_doe_command(const std::vector<std::string>& args, std::ostream& out) {
  help_if_asked(args, kUsage);
  if (args.empty()) throw std::invalid_argument(std::string("doe: which command?\n") + kUsage);
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (args[0] == "design") return design(rest, out);
  if (args[0] == "analyze") return analyze(rest, out);
  if (args[0] == "path") return path(rest, out);
  throw std::invalid_argument("doe: unknown command '" + args[0] + "'\n" + kUsage);
}

}  // namespace soilcal::service
