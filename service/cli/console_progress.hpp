#pragma once
/// Progress of a long command (a rig run) on a stream, normally stderr. On a terminal: one line
/// rewritten in place with the phase, the percentage, the elapsed time and an estimate of the
/// time left, at most 5 times a second. Otherwise (a log file, a pipe, a CI job): a line when the
/// phase changes and one at every further 10 %, so a log stays short.

#include <chrono>
#include <ostream>
#include <string>
#include <string_view>

namespace soilcal::service {

class ConsoleProgress {
 public:
  ConsoleProgress(std::ostream& out, bool terminal);
  /// On std::cerr, a terminal if stderr is a TTY.
  static ConsoleProgress on_stderr();

  /// `fraction` of the whole run in [0, 1], in `phase` ("filling", "lifting", ...).
  void update(std::string_view phase, double fraction);
  /// Ends the in-place line on a terminal (call once, after the run).
  void finish();

 private:
  using Clock = std::chrono::steady_clock;
  std::string line(std::string_view phase, double fraction) const;

  std::ostream& out_;
  bool terminal_;
  Clock::time_point start_ = Clock::now(), last_print_{};
  std::string phase_;
  int decile_ = -1;  // last 10 % step printed (not a terminal)
  bool printed_ = false;
};

}  // namespace soilcal::service
