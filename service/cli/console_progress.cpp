#include "service/cli/console_progress.hpp"

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <iostream>

namespace soilcal::service {
namespace {

std::string minutes_seconds(double s) {
  char buf[32];
  const long t = std::lround(s);
  std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

}  // namespace

ConsoleProgress::ConsoleProgress(std::ostream& out, bool terminal) : out_(out), terminal_(terminal) {}

ConsoleProgress ConsoleProgress::on_stderr() { return ConsoleProgress(std::cerr, isatty(STDERR_FILENO) == 1); }

std::string ConsoleProgress::line(std::string_view phase, double fraction) const {
  const double elapsed_s = std::chrono::duration<double>(Clock::now() - start_).count();
  char buf[160];
  // the fractions of the phases are planned shares of the run, so the estimate is rough
  const std::string eta = fraction > 0.02 ? minutes_seconds(elapsed_s * (1.0 - fraction) / fraction) : std::string("?");
  std::snprintf(buf, sizeof buf, "soilcal: %-13.*s %3d %%  elapsed %s  ETA %s", static_cast<int>(phase.size()),
                phase.data(), static_cast<int>(100.0 * fraction), minutes_seconds(elapsed_s).c_str(), eta.c_str());
  return buf;
}

void ConsoleProgress::update(std::string_view phase, double fraction) {
  const bool new_phase = phase != phase_;
  if (new_phase) phase_ = phase;
  if (terminal_) {
    const auto now = Clock::now();
    if (!new_phase && printed_ && now - last_print_ < std::chrono::milliseconds(200)) return;
    last_print_ = now;
    out_ << '\r' << line(phase, fraction) << "\033[K" << std::flush;
    printed_ = true;
    return;
  }
  const int decile = static_cast<int>(10.0 * fraction);
  if (!new_phase && decile <= decile_) return;
  decile_ = decile;
  out_ << line(phase, fraction) << std::endl;
}

void ConsoleProgress::finish() {
  if (terminal_ && printed_) out_ << '\n' << std::flush;
  printed_ = false;
}

}  // namespace soilcal::service
