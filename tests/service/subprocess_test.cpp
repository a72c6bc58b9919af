// run_command (service/exec/subprocess.hpp) on real child processes.
#include <gtest/gtest.h>

#include <chrono>

#include "service/exec/subprocess.hpp"

namespace soilcal::service {
namespace {
using Clock = std::chrono::steady_clock;

// Moved from tests/slurm/slurm_executor_test.cpp (SlurmCommand.CapturesOutputAndExitStatus).
TEST(Subprocess, CapturesOutputAndExitStatus) {
  const CommandOutput ok = run_command({"sh", "-c", "echo out; echo err >&2; exit 3"});
  EXPECT_EQ(ok.status, 3);
  EXPECT_EQ(ok.out, "out\n");
  EXPECT_EQ(ok.err, "err\n");
  EXPECT_EQ(run_command({"soilcal-no-such-command"}).status, 127);
  const auto t0 = Clock::now();
  EXPECT_EQ(run_command({"sleep", "5"}, 0.3).status, 124);
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 3.0);
}

TEST(Subprocess, ReadsBothPipesPastTheirBuffers) {
  // 256 KiB on each stream, interleaved: more than a pipe holds, so reading only one stream at a
  // time would deadlock with the child blocked on the other.
  const CommandOutput r = run_command(
      {"sh", "-c", "i=0; while [ $i -lt 64 ]; do head -c 4096 /dev/zero; head -c 4096 /dev/zero >&2; i=$((i+1)); done"},
      30);
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out.size(), 64u * 4096u);
  EXPECT_EQ(r.err.size(), 64u * 4096u);
}

TEST(Subprocess, TimeoutKillsTheChildAndKeepsWhatItPrinted) {
  const auto t0 = Clock::now();
  const CommandOutput r = run_command({"sh", "-c", "echo started; exec sleep 30"}, 0.5);
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 5.0);
  EXPECT_EQ(r.status, 124);
  EXPECT_EQ(r.out, "started\n");
  EXPECT_NE(r.err.find("timed out"), std::string::npos) << r.err;
}

TEST(Subprocess, SignalsAndStdinFromDevNull) {
  EXPECT_EQ(run_command({"sh", "-c", "kill -TERM $$"}).status, 128 + 15);
  const CommandOutput r = run_command({"sh", "-c", "cat; echo end"});  // stdin is /dev/null: cat ends at once
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out, "end\n");
  EXPECT_EQ(run_command({}).status, 127);
}

}  // namespace
}  // namespace soilcal::service
