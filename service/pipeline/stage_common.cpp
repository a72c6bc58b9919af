#include <cmath>

#include "service/pipeline/stage_plan.hpp"

namespace soilcal::service {
namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

std::uint64_t hash_text(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a
  for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

}  // namespace

std::uint64_t run_seed(std::uint64_t master, const std::string& stage, int point, int replicate) {
  std::uint64_t h = splitmix64(master ^ hash_text(stage));
  h = splitmix64(h ^ static_cast<std::uint64_t>(point));
  h = splitmix64(h ^ (static_cast<std::uint64_t>(replicate) << 32));
  return h >> 1;  // SQLite integers are signed 64-bit
}

std::uint64_t retry_seed(std::uint64_t seed, int attempt) {
  return splitmix64(seed ^ (0xA5A5A5A5ull * static_cast<std::uint64_t>(attempt))) >> 1;
}

std::map<std::string, double> coded_values(const store::RunRecord& run) {
  return nlohmann::json::parse(run.coded_json).get<std::map<std::string, double>>();
}

std::vector<PointSummary> summarize_points(const std::vector<store::RunRecord>& runs) {
  std::map<int, std::vector<const store::RunRecord*>> by_point;
  for (const auto& r : runs)
    if (r.status == "done" && r.response) by_point[r.point_index].push_back(&r);
  std::vector<PointSummary> out;
  for (const auto& [idx, rs] : by_point) {
    PointSummary s;
    s.index = idx;
    s.n = static_cast<int>(rs.size());
    for (const auto* r : rs) s.mean += *r->response / s.n;
    double ss = 0;
    for (const auto* r : rs) ss += (*r->response - s.mean) * (*r->response - s.mean);
    s.sd = s.n > 1 ? std::sqrt(ss / (s.n - 1)) : 0.0;
    s.coded = nlohmann::json::parse(rs.front()->coded_json);
    s.params = nlohmann::json::parse(rs.front()->params_json);
    out.push_back(s);
  }
  return out;
}

}  // namespace soilcal::service
