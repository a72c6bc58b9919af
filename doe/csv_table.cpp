#include "doe/csv_table.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace soilcal::doe {
namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r\"");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r\"");
  return s.substr(a, b - a + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

CsvTable parse_csv(std::istream& in) {
  CsvTable t;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    auto cells = split(line);
    if (t.columns.empty()) {
      t.columns = cells;
      for (const auto& c : t.columns)
        if (c.empty()) throw std::invalid_argument("csv line " + std::to_string(line_no) + ": empty column name");
      continue;
    }
    if (cells.size() != t.columns.size())
      throw std::invalid_argument("csv line " + std::to_string(line_no) + ": " + std::to_string(cells.size()) +
                                  " cells, header has " + std::to_string(t.columns.size()));
    t.cells.push_back(std::move(cells));
  }
  if (t.columns.empty()) throw std::invalid_argument("csv: no header line");
  return t;
}

bool is_bookkeeping_column(const std::string& name) {
  return name == "std_order" || name == "run_order" || name == "point_type" ||
         (name.size() > 8 && name.ends_with("_natural"));
}

Dataset dataset_from_csv(const CsvTable& table, const std::string& response, std::vector<std::string> factors) {
  auto index_of = [&](const std::string& name) {
    const auto it = std::find(table.columns.begin(), table.columns.end(), name);
    if (it == table.columns.end())
      throw std::invalid_argument("csv: missing column '" + name + "' (columns: " + [&] {
        std::string all;
        for (const auto& c : table.columns) all += (all.empty() ? "" : ", ") + c;
        return all;
      }() + ")");
    return static_cast<std::size_t>(it - table.columns.begin());
  };
  const std::size_t ycol = index_of(response);
  if (factors.empty())
    for (const auto& c : table.columns)
      if (c != response && !is_bookkeeping_column(c)) factors.push_back(c);
  if (factors.empty()) throw std::invalid_argument("csv: no factor columns besides '" + response + "'");
  std::vector<std::size_t> xcols;
  for (const auto& f : factors) xcols.push_back(index_of(f));

  auto number = [&](std::size_t row, std::size_t col) {
    const std::string& cell = table.cells[row][col];
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(cell, &used);
    } catch (const std::logic_error&) {
      used = 0;
    }
    if (cell.empty() || used != cell.size() || !std::isfinite(v))
      throw std::invalid_argument("csv row " + std::to_string(row + 1) + ", column '" + table.columns[col] + "': '" +
                                  cell + "' is not a finite number");
    return v;
  };
  Dataset d;
  d.factor_names = factors;
  d.response_name = response;
  const auto n = static_cast<Eigen::Index>(table.cells.size());
  d.x.resize(n, static_cast<Eigen::Index>(factors.size()));
  d.y.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    d.y(i) = number(static_cast<std::size_t>(i), ycol);
    for (std::size_t j = 0; j < xcols.size(); ++j)
      d.x(i, static_cast<Eigen::Index>(j)) = number(static_cast<std::size_t>(i), xcols[j]);
  }
  return d;
}

}  // namespace soilcal::doe
