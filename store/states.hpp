#pragma once
/// The one state machine of campaigns and runs: their states, the names stored in SQL (the CHECK
/// constraints of schema.cpp list exactly these names; tests/service/campaign_store_test.cpp holds them to
/// it) and the allowed transitions. The store refuses any other transition inside the same
/// transaction that reads the current state, so a cancel, once acknowledged, stays.

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

namespace soilcal::store {

enum class CampaignState { queued, running, done, failed, cancelled };
enum class RunState { queued, running, done, failed, cancelled };
/// A stage is created running (its runs queued) and ends done (analysed), failed or cancelled.
enum class StageState { running = 1, done, failed, cancelled };

/// The SQL names, in enum order (the same five for both).
inline constexpr std::array<std::string_view, 5> kStateNames{"queued", "running", "done", "failed", "cancelled"};

inline std::string to_string(CampaignState s) { return std::string(kStateNames[static_cast<std::size_t>(s)]); }
inline std::string to_string(RunState s) { return std::string(kStateNames[static_cast<std::size_t>(s)]); }
inline std::string to_string(StageState s) { return std::string(kStateNames[static_cast<std::size_t>(s)]); }

template <class State>
std::optional<State> state_named(std::string_view name) {
  for (std::size_t i = 0; i < kStateNames.size(); ++i)
    if (kStateNames[i] == name) {
      if constexpr (std::is_same_v<State, StageState>)
        if (i == 0) return std::nullopt;  // a stage is never queued
      return static_cast<State>(i);
    }
  return std::nullopt;
}

/// done, failed and cancelled: nothing runs any more.
inline bool is_terminal(CampaignState s) {
  return s == CampaignState::done || s == CampaignState::failed || s == CampaignState::cancelled;
}
inline bool is_terminal(RunState s) { return s == RunState::done || s == RunState::failed || s == RunState::cancelled; }

/// queued -> running | cancelled | failed; running -> done | failed | cancelled; and the one exit
/// from a terminal state: done -> running when direct shear measurements arrive for a finished
/// calibration (the validation stages then run). failed and cancelled are final.
inline bool allowed(CampaignState from, CampaignState to) {
  using S = CampaignState;
  switch (from) {
    case S::queued: return to == S::running || to == S::cancelled || to == S::failed;
    case S::running: return to == S::done || to == S::failed || to == S::cancelled;
    case S::done: return to == S::running;
    case S::failed:
    case S::cancelled: return false;
  }
  return false;
}

/// queued -> running | cancelled; running -> done | failed | cancelled | queued (a retry, or a
/// restart re-queues what was in flight). Terminal states are final.
inline bool allowed(RunState from, RunState to) {
  using S = RunState;
  switch (from) {
    case S::queued: return to == S::running || to == S::cancelled;
    case S::running: return to == S::done || to == S::failed || to == S::cancelled || to == S::queued;
    case S::done:
    case S::failed:
    case S::cancelled: return false;
  }
  return false;
}

}  // namespace soilcal::store
