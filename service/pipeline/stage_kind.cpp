#include "service/pipeline/stage_kind.hpp"

#include <array>
#include <charconv>

namespace soilcal::service {
namespace {

struct KindName {
  StageKind kind;
  std::string_view name;
};
constexpr std::array<KindName, 10> kNames{{{StageKind::pilot, "pilot"},
                                           {StageKind::screening, "pb"},
                                           {StageKind::path, "sa"},
                                           {StageKind::path_check, "sa_check"},
                                           {StageKind::surface, "bb"},
                                           {StageKind::verification, "verify"},
                                           {StageKind::shear_validation, "ds"},
                                           {StageKind::effects, "effects"},
                                           {StageKind::recalibration, "recal"},
                                           {StageKind::confirmation, "confirm"}}};

std::string_view base_name(StageKind kind) {
  for (const auto& k : kNames)
    if (k.kind == kind) return k.name;
  return "?";
}

}  // namespace

std::string stage_name(StageId id) {
  std::string name(base_name(id.kind));
  if (id.kind == StageKind::verification && id.attempt > 1) name.append("_").append(std::to_string(id.attempt));
  return name;
}

std::optional<StageId> parse_stage_name(std::string_view name) {
  for (const auto& k : kNames)
    if (name == k.name) return StageId{k.kind, 1};
  const std::string_view verify = base_name(StageKind::verification);
  if (name.size() > verify.size() + 1 && name.substr(0, verify.size()) == verify && name[verify.size()] == '_') {
    int attempt = 0;
    const char* first = name.data() + verify.size() + 1;
    const char* last = name.data() + name.size();
    const auto [end, ec] = std::from_chars(first, last, attempt);
    if (ec == std::errc() && end == last && attempt >= 2 && *first != '0')
      return StageId{StageKind::verification, attempt};
  }
  return std::nullopt;
}

std::string planned_stage_state() { return "planned"; }

std::string seed_key(StageId id) { return stage_name(id); }
std::string validation_aor_seed_key() { return stage_name(StageKind::shear_validation).append("_aor"); }

}  // namespace soilcal::service
