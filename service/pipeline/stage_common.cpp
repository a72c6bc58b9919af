#include <cmath>

#include "core/rigs/presets.hpp"
#include "service/pipeline/stage_plan.hpp"
#include "store/states.hpp"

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

SampleStats sample_stats(const std::vector<double>& v) {
  SampleStats s;
  s.n = static_cast<int>(v.size());
  s.values = v;
  double ss = 0;
  for (double x : v) s.mean += x / static_cast<double>(v.size());
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.sd = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  return s;
}

std::uint64_t run_seed(std::uint64_t master, const std::string& key, int point, int replicate) {
  std::uint64_t h = splitmix64(master ^ hash_text(key));
  h = splitmix64(h ^ static_cast<std::uint64_t>(point));
  h = splitmix64(h ^ (static_cast<std::uint64_t>(replicate) << 32));
  return h >> 1;  // SQLite integers are signed 64-bit
}

std::vector<std::int64_t> replicate_seeds(std::uint64_t master, const std::string& key, int point, int n) {
  std::vector<std::int64_t> seeds;
  for (int r = 0; r < n; ++r) seeds.push_back(static_cast<std::int64_t>(run_seed(master, key, point, r)));
  return seeds;
}

std::uint64_t retry_seed(std::uint64_t seed, int attempt) {
  return splitmix64(seed ^ (0xA5A5A5A5ull * static_cast<std::uint64_t>(attempt))) >> 1;
}

double preset_gamma_exponent(const std::string& preset) {
  return core::aor_coarse_graining(core::preset_from_name(preset)).gamma_exponent;
}

bool finished_ok(const store::RunRecord& run) {
  return run.status == store::to_string(store::RunState::done) && run.response.has_value();
}

std::map<std::string, double> coded_values(const store::RunRecord& run) {
  return nlohmann::json::parse(run.coded_json).get<std::map<std::string, double>>();
}

std::vector<PointSummary> summarize_points(const std::vector<store::RunRecord>& runs) {
  std::map<int, std::vector<const store::RunRecord*>> by_point;
  for (const auto& r : runs)
    if (finished_ok(r)) by_point[r.point_index].push_back(&r);
  std::vector<PointSummary> out;
  for (const auto& [idx, rs] : by_point) {
    std::vector<double> responses;
    for (const auto* r : rs) responses.push_back(*r->response);
    PointSummary s{idx, sample_stats(responses), nlohmann::json::parse(rs.front()->coded_json),
                   nlohmann::json::parse(rs.front()->params_json)};
    out.push_back(s);
  }
  return out;
}

}  // namespace soilcal::service
