// What a run's bits depend on (issue 11, docs/REPRODUCIBILITY.md): a campaign point run by the
// real binary records the build, CPU and thread count that computed it, and gives the same bits
// when it runs as on another CPU of the kind: here the same machine with AVX-512 hidden from
// glibc's dispatch (GLIBC_TUNABLES) and the engine on its portable contact kernel
// (SOILCAL_CONTACT_KERNEL), as on a Zen 3 beside a Zen 4/5. On a CPU without AVX-512 both runs
// see the same machine and the test still checks repeatability.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {
using nlohmann::json;
namespace fs = std::filesystem;

json run_point(const json& job, const std::string& env, const std::string& tag) {
  const fs::path dir = fs::temp_directory_path() / ("soilcal_repro_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path in = dir / (tag + "_in.json"), out = dir / (tag + "_out.json");
  std::ofstream(in) << job.dump();
  const std::string cmd =
      env + " " + SOILCAL_BINARY + " run-point --spec " + in.string() + " --out " + out.string() + " 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream f(out);
  std::stringstream s;
  s << f.rdbuf();
  fs::remove_all(dir);
  return json::parse(s.str());
}

// The result without what legitimately differs between two runs of one point.
json physics(json r) {
  r.erase("wall_s");
  r["result"].erase("wall_s");
  r["result"].erase("provenance");
  return r;
}

const json kJob = {
    {"run_id", 1}, {"campaign_id", 1}, {"rig", "aor"}, {"preset", "quick"}, {"parameters", json::object()},
    {"seed", 5},   {"attempt", 2}};

TEST(Reproducibility, ARunRecordsWhatDeterminesItsBits) {
  const json r = run_point(kJob, "", "record");
  ASSERT_TRUE(r.at("ok").get<bool>()) << r.dump();
  const json& p = r.at("result").at("provenance");
  EXPECT_FALSE(p.at("binary").at("commit").get<std::string>().empty());
  EXPECT_EQ(p.at("binary").at("march"), SOILCAL_ARCH);
  EXPECT_EQ(p.at("binary").at("fp_contract"), "fast");
  EXPECT_NE(p.at("binary").at("compiler").get<std::string>(), "");
  EXPECT_FALSE(p.at("cpu").at("vendor").get<std::string>().empty());
  EXPECT_FALSE(p.at("glibc").get<std::string>().empty());
  EXPECT_EQ(p.at("threads"), 1);
  EXPECT_EQ(p.at("attempt"), 2);
  if (std::string(SOILCAL_ARCH) == "x86-64-v3") {
    const json& isa = p.at("cpu").at("isa");
    EXPECT_NE(std::find(isa.begin(), isa.end(), "avx2"), isa.end());
    EXPECT_NE(std::find(isa.begin(), isa.end(), "fma"), isa.end());
  }
}

TEST(Reproducibility, SameBitsWhenTheCLibrarySeesACpuWithoutAvx512) {
  const json plain = run_point(kJob, "", "plain");
  const json masked = run_point(kJob,
                                "SOILCAL_CONTACT_KERNEL=portable "
                                "GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX512F,-AVX512VL,-AVX512DQ,-AVX512BW,-AVX512CD",
                                "masked");
  EXPECT_EQ(masked.at("result").at("provenance").at("contact_kernel"), "portable");
  ASSERT_TRUE(plain.at("ok").get<bool>()) << plain.dump();
  EXPECT_EQ(plain.at("response").get<double>(), masked.at("response").get<double>());  // bit for bit
  EXPECT_EQ(physics(plain), physics(masked));
}

}  // namespace
