#pragma once
/// Reading run tables from CSV (a header line, then one run per line).

#include <istream>
#include <string>
#include <vector>

#include "doe/least_squares.hpp"

namespace soilcal::doe {

struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> cells;  ///< rows of raw cells, one per column
};

/// Parses comma-separated text; blank lines and lines starting with '#' are skipped; cells are
/// trimmed. Throws std::invalid_argument naming the line when a row has the wrong cell count.
CsvTable parse_csv(std::istream& in);

/// Columns written by `to_csv(Design)` that are bookkeeping, not factors.
bool is_bookkeeping_column(const std::string& name);

/// The dataset of `response` against `factors` (default: every other non-bookkeeping column).
/// Throws std::invalid_argument naming a missing column or the row and column of a non-numeric cell.
Dataset dataset_from_csv(const CsvTable& table, const std::string& response,
                         std::vector<std::string> factors = {});

}  // namespace soilcal::doe
