#pragma once
/// Access to the paper's tables (../shared/seed/paper_tables.json) for tests.

#include <nlohmann/json.hpp>

#include "doe/least_squares.hpp"

namespace soilcal::test {

/// The parsed paper_tables.json, found through $SOILCAL_SEED_DIR or ../shared/seed relative to
/// the source tree. Fails the calling test (throws) if the file is missing.
const nlohmann::json& paper_tables();

/// A run table ("pb_runs", "bb_runs") as a dataset: the first `factors` columns are factors, the
/// last is the response. `skip_center` drops all-zero rows (Table A1 leaves the centre run out).
doe::Dataset paper_dataset(const std::string& table, bool skip_center = false);

}  // namespace soilcal::test
