// The pair loop's two ways to find the listed pairs in reach (World::pair_rows, PairLoop): the
// flat scan (reach_scan.hpp, scalar in the portable kernel, 8 entries at a time in the AVX-512
// one) and the row-by-row loop must take the same pairs in the same order, so one trajectory to
// the bit: on a jittered lattice that collapses (contacts form and break at every rebuild),
// Hertz and JKR with type A rolling, on one and two threads, and on the angle-of-repose rig
// (JKR, EPSD, the cylinder's walls).
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <vector>

#include "core/contact/contact_kernels.hpp"
#include "core/rigs/presets.hpp"
#include "core/scenes/aor_bench.hpp"
#include "core/scenes/settle_scene.hpp"
#include "core/world.hpp"

namespace soilcal::core {
namespace {

// Selects a loop and a kernel for the scope; back to the defaults after.
struct Selection {
  Selection(PairLoop loop, ContactKernel kernel) {
    select_pair_loop(loop);
    select_contact_kernel(kernel);
  }
  ~Selection() {
    select_pair_loop(PairLoop::automatic);
    select_contact_kernel(contact_kernel_available(ContactKernel::avx512) ? ContactKernel::avx512
                                                                          : ContactKernel::portable);
  }
  Selection(const Selection&) = delete;
  Selection& operator=(const Selection&) = delete;
};

std::vector<ContactKernel> kernels() {
  std::vector<ContactKernel> k{ContactKernel::portable};
  if (contact_kernel_available(ContactKernel::avx512)) k.push_back(ContactKernel::avx512);
  return k;
}

SettleResult settle_with(PairLoop loop, ContactKernel kernel, bool jkr, int threads) {
  const Selection s(loop, kernel);
  SettleOptions o;
  o.particles = 2744;  // 14^3
  o.steps = 3000;
  o.jkr = jkr;
  o.dense = true;
  o.rolling_friction = 0.0;  // the columns collapse into a random packing
  o.threads = threads;
  return run_settle(o);
}

TEST(PairLoop, TheScanGivesTheRowLoopsBitsOnACollapsingPacking) {
  for (const bool jkr : {false, true})
    for (const int threads : {1, 2}) {
      SCOPED_TRACE(testing::Message() << (jkr ? "JKR" : "Hertz") << ", " << threads << " thread(s)");
      const SettleResult row = settle_with(PairLoop::fused, ContactKernel::portable, jkr, threads);
      ASSERT_TRUE(row.ok) << row.error;
      EXPECT_GT(row.neighbor_rebuilds, 3u);
      EXPECT_GT(row.pair_contacts, row.particles / 2);
      for (const ContactKernel k : kernels()) {
        SCOPED_TRACE(contact_kernel_name(k));
        const SettleResult scan = settle_with(PairLoop::scan, k, jkr, threads);
        ASSERT_TRUE(scan.ok) << scan.error;
        EXPECT_EQ(std::bit_cast<std::uint64_t>(scan.position_sum_m), std::bit_cast<std::uint64_t>(row.position_sum_m));
        EXPECT_EQ(scan.pair_contacts, row.pair_contacts);
        EXPECT_EQ(scan.wall_contacts, row.wall_contacts);
        EXPECT_EQ(scan.neighbor_rebuilds, row.neighbor_rebuilds);
      }
    }
}

TEST(PairLoop, TheScanGivesTheRowLoopsAngleOfRepose) {
  const AorSpec spec = aor_preset(Preset::quick);
  AorBenchResult row, scan;
  {
    const Selection s(PairLoop::fused, ContactKernel::portable);
    row = run_aor_bench(spec, SoilParameters{}, 1);
  }
  {
    const Selection s(PairLoop::scan, kernels().back());
    scan = run_aor_bench(spec, SoilParameters{}, 1);
  }
  ASSERT_TRUE(row.run.ok) << row.run.error;
  ASSERT_TRUE(scan.run.ok) << scan.run.error;
  EXPECT_EQ(std::bit_cast<std::uint64_t>(scan.run.aor_deg), std::bit_cast<std::uint64_t>(row.run.aor_deg));
  EXPECT_EQ(scan.run.steps, row.run.steps);
}

TEST(PairLoop, IsChosenByName) {
  EXPECT_EQ(pair_loop_from_name("scan"), PairLoop::scan);
  EXPECT_EQ(pair_loop_from_name("fused"), PairLoop::fused);
  EXPECT_EQ(pair_loop_from_name("automatic"), PairLoop::automatic);
  EXPECT_THROW(pair_loop_from_name("simd"), std::invalid_argument);
}

}  // namespace
}  // namespace soilcal::core
