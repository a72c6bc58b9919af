#pragma once
/// The stages a campaign has run so far, read back as types.

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "service/json/analysis_json.hpp"
#include "service/pipeline/stage_kind.hpp"
#include "store/campaign_store.hpp"
#include "store/states.hpp"

namespace soilcal::service {

class CampaignHistory {
 public:
  explicit CampaignHistory(std::vector<store::StageRecord> stages) : stages_(std::move(stages)) {}

  const std::vector<store::StageRecord>& stages() const { return stages_; }
  /// The last analysed (done) stage of `kind`, or null.
  const store::StageRecord* last_done(StageKind kind) const {
    const store::StageRecord* found = nullptr;
    for (const auto& s : stages_)
      if (is(s, kind) && s.state == store::to_string(store::StageState::done) && !s.analysis_json.empty()) found = &s;
    return found;
  }
  /// Every analysed stage of `kind`, in order (the verification attempts).
  std::vector<const store::StageRecord*> all_done(StageKind kind) const {
    std::vector<const store::StageRecord*> out;
    for (const auto& s : stages_)
      if (is(s, kind) && s.state == store::to_string(store::StageState::done) && !s.analysis_json.empty())
        out.push_back(&s);
    return out;
  }
  template <class Analysis>
  std::optional<Analysis> analysis_if(StageKind kind) const {
    const auto* s = last_done(kind);
    if (!s) return std::nullopt;
    return nlohmann::json::parse(s->analysis_json).get<Analysis>();
  }
  /// The analysis of the last done stage of `kind`; throws std::runtime_error when none ran.
  template <class Analysis>
  Analysis analysis(StageKind kind) const {
    return nlohmann::json::parse(required(kind).analysis_json).get<Analysis>();
  }
  template <class Design>
  Design design(StageKind kind) const {
    return nlohmann::json::parse(required(kind).design_json).get<Design>();
  }

  static bool is(const store::StageRecord& s, StageKind kind) {
    const auto id = parse_stage_name(s.name);
    return id && id->kind == kind;
  }

 private:
  const store::StageRecord& required(StageKind kind) const {
    if (const auto* s = last_done(kind)) return *s;
    throw std::runtime_error("stage " + stage_name(kind) + " missing");
  }
  std::vector<store::StageRecord> stages_;
};

}  // namespace soilcal::service
