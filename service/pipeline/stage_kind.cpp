#include "service/pipeline/stage_kind.hpp"

#include <array>
#include <charconv>

namespace soilcal::service {
namespace {

struct KindName {
  StageKind kind;
  std::string_view name;
};
constexpr std::array<KindName, 11> kNames{{{StageKind::pilot, "pilot"},
                                           {StageKind::screening, "pb"},
                                           {StageKind::path, "sa"},
                                           {StageKind::path_check, "sa_check"},
                                           {StageKind::surface, "bb"},
                                           {StageKind::verification, "verify"},
                                           {StageKind::shear_validation, "ds"},
                                           {StageKind::effects, "effects"},
                                           {StageKind::recalibration, "recal"},
                                           {StageKind::confirmation, "confirm"},
                                           {StageKind::tillage, "tillage"}}};

std::string_view base_name(StageKind kind) {
  for (const auto& k : kNames)
    if (k.kind == kind) return k.name;
  return "?";
}

// The kinds a campaign can run more than once: pb_2, ..., verify_2, ..., ds_2, effects_2, ..., tillage_2, ...
bool numbered(StageKind kind) {
  return kind == StageKind::screening || kind == StageKind::surface || kind == StageKind::verification ||
         kind == StageKind::shear_validation || kind == StageKind::effects || kind == StageKind::tillage;
}

// "<base>_<attempt>" with attempt >= 2 and no leading zero
std::optional<int> attempt_suffix(std::string_view name, std::string_view base) {
  if (name.size() <= base.size() + 1 || name.substr(0, base.size()) != base || name[base.size()] != '_')
    return std::nullopt;
  int attempt = 0;
  const char* first = name.data() + base.size() + 1;
  const char* last = name.data() + name.size();
  const auto [end, ec] = std::from_chars(first, last, attempt);
  if (ec != std::errc() || end != last || attempt < 2 || *first == '0') return std::nullopt;
  return attempt;
}

}  // namespace

std::string stage_name(StageId id) {
  std::string name(base_name(id.kind));
  if (numbered(id.kind) && id.attempt > 1) name.append("_").append(std::to_string(id.attempt));
  return name;
}

std::optional<StageId> parse_stage_name(std::string_view name) {
  for (const auto& k : kNames)
    if (name == k.name) return StageId{k.kind, 1};
  for (const auto& k : kNames)
    if (numbered(k.kind))
      if (const auto attempt = attempt_suffix(name, k.name)) return StageId{k.kind, *attempt};
  return std::nullopt;
}

std::string planned_stage_state() { return "planned"; }

// A screening or surface round adds replicates to the points of the one before: the same first
// seeds, which the cache serves.
std::string seed_key(StageId id) {
  const bool rounds = id.kind == StageKind::screening || id.kind == StageKind::surface;
  return rounds ? stage_name(id.kind) : stage_name(id);
}
std::string validation_aor_seed_key() { return stage_name(StageKind::shear_validation).append("_aor"); }

}  // namespace soilcal::service
