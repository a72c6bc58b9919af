#include "paper_tables.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace soilcal::test {

const nlohmann::json& paper_tables() {
  static const nlohmann::json tables = [] {
    std::filesystem::path dir;
    if (const char* env = std::getenv("SOILCAL_SEED_DIR")) dir = env;
    else dir = std::filesystem::path(SOILCAL_SOURCE_DIR) / ".." / "shared" / "seed";
    std::ifstream in(dir / "paper_tables.json");
    if (!in) throw std::runtime_error("cannot open " + (dir / "paper_tables.json").string());
    return nlohmann::json::parse(in);
  }();
  return tables;
}

doe::Dataset paper_dataset(const std::string& table, bool skip_center) {
  const auto& t = paper_tables().at(table);
  const auto& columns = t.at("columns");
  const auto& rows = t.at("rows");
  const int k = static_cast<int>(columns.size()) - 1;
  std::vector<std::vector<double>> kept;
  for (const auto& r : rows) {
    bool center = true;
    for (int j = 0; j < k; ++j) center = center && r[j].get<double>() == 0.0;
    if (!(skip_center && center)) kept.push_back(r.get<std::vector<double>>());
  }
  doe::Dataset d;
  for (int j = 0; j < k; ++j) d.factor_names.push_back(columns[j].get<std::string>());
  d.response_name = columns[k].get<std::string>();
  d.x.resize(static_cast<Eigen::Index>(kept.size()), k);
  d.y.resize(static_cast<Eigen::Index>(kept.size()));
  for (std::size_t i = 0; i < kept.size(); ++i) {
    for (int j = 0; j < k; ++j) d.x(static_cast<Eigen::Index>(i), j) = kept[i][static_cast<std::size_t>(j)];
    d.y(static_cast<Eigen::Index>(i)) = kept[i][static_cast<std::size_t>(k)];
  }
  return d;
}

}  // namespace soilcal::test
