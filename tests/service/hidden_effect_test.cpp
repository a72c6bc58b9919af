// The validation loop on data with an undeclared effect (issue 6): "measured" data made by
// `soilcal synth` with hidden bonds, with nothing hidden, and with a hidden sliding friction
// change, each run through the real service over HTTP as a campaign that validates a given
// parameter set on the direct shear test. One server and one database for the three cases: the
// base model's runs (same parameters, test and seed) are simulated once and reused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "service_process.hpp"

namespace {
using nlohmann::json;
using namespace std::chrono_literals;
namespace t = soilcal::testing;

std::string run_command(const std::string& cmd) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  if (!pipe) throw std::runtime_error("cannot run " + cmd);
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, pipe.get())) out.append(buf, n);
  return out;
}

// The calibrated set under test: Table 6 (the paper's AoR calibration), JKR only.
const json kCalibrated = {{"soil_soil_static_friction", 0.734}, {"soil_soil_rolling_friction", 0.151},
                          {"jkr_surface_energy_J_m2", 0.33}};
constexpr double kHiddenBondStress_Pa = 2.5e5;
constexpr double kHiddenFriction = 0.1;  // the strength is flat in friction above ~0.2

json synthesize(const std::string& hidden, int seed) {
  const std::string params = (std::filesystem::temp_directory_path() / ("soilcal_synth_base_" + std::to_string(getpid()) + ".json")).string();
  { std::ofstream(params) << kCalibrated.dump(); }
  const std::string cmd = std::string(SOILCAL_BINARY) + " synth --preset quick --params " + params + " --hidden " + hidden +
                          " --specimens 2 --noise-kPa 1.5 --aor-replicates 3 --threads 2 --seed " + std::to_string(seed);
  const json out = json::parse(run_command(cmd));
  return out;
}

json run_campaign(httplib::Client& c, const std::string& name, const json& measurements) {
  const json spec = {{"name", name}, {"preset", "quick"}, {"seed", 3}, {"calibrated_parameters", kCalibrated},
                     {"measurements", measurements},
                     {"plan", {{"validate", {{"candidates", {"bonds", "surface_energy", "sliding_friction"}}}}}}};
  auto created = c.Post("/api/campaigns", spec.dump(), "application/json");
  if (!created || created->status != 201) throw std::runtime_error("POST failed: " + (created ? created->body : "no answer"));
  const std::string base = "/api/campaigns/" + std::to_string(json::parse(created->body)["id"].get<int>());
  json campaign;
  for (int i = 0; i < 9000; ++i) {  // up to 30 minutes
    campaign = t::get(c, base);
    if (campaign["state"] != "running" && campaign["state"] != "queued") break;
    std::this_thread::sleep_for(200ms);
  }
  if (campaign["state"] != "done") throw std::runtime_error(name + " ended " + campaign.dump(2));
  json report = t::get(c, base + "/report");
  report["parameters_result"] = t::get(c, base + "/parameters");
  return report;
}

TEST(HiddenEffects, TheLoopFindsBondsFindsFrictionAndAddsNothingWhenNothingIsHidden) {
  const json bonds_data = synthesize("bonds=" + std::to_string(kHiddenBondStress_Pa), 101);
  const json none_data = synthesize("none", 102);
  const json friction_data = synthesize("soil_soil_static_friction=" + std::to_string(kHiddenFriction), 103);

  const std::string db = (std::filesystem::temp_directory_path() / ("soilcal_hidden_" + std::to_string(getpid()) + ".sqlite")).string();
  for (const char* s : {"", "-wal", "-shm"}) std::filesystem::remove(db + s);
  const int port = t::free_port();
  const pid_t server = t::start_server(db, port);
  httplib::Client c("127.0.0.1", port);
  c.set_read_timeout(30, 0);
  t::get(c, "/api/health");

  {
    SCOPED_TRACE("hidden bonds");
    const json r = run_campaign(c, "hidden-bonds", bonds_data["measurements"]);
    std::cout << "[hidden bonds] " << r["attribution"].dump() << "\n  added " << r["added_effect"].dump()
              << "\n  rmse " << r["before"]["direct_shear"]["rmse_kPa"] << " -> " << r["after"]["direct_shear"]["rmse_kPa"]
              << ", AoR " << r["after"]["angle_of_repose"].dump() << std::endl;
    EXPECT_TRUE(r["residual_significant"].get<bool>());
    ASSERT_EQ(r["attribution"]["chosen"], "bonds") << r["attribution"].dump(2);
    const double found = r["added_effect"]["value"].get<double>();
    EXPECT_NEAR(found, kHiddenBondStress_Pa, 0.25 * kHiddenBondStress_Pa);
    EXPECT_GE(r["direct_shear_rmse_ratio"].get<double>(), 3.0);
    EXPECT_TRUE(r["after"]["angle_of_repose"]["within_measured_sd"].get<bool>());
    EXPECT_EQ(r["parameters_result"]["parameters"]["bonds_enabled"].get<double>(), 1.0);
  }
  {
    SCOPED_TRACE("nothing hidden");
    const json r = run_campaign(c, "hidden-none", none_data["measurements"]);
    std::cout << "[nothing hidden] " << r["before"]["direct_shear"].dump() << std::endl;
    EXPECT_FALSE(r["residual_significant"].get<bool>()) << r["before"]["envelope_comparison"].dump(2);
    EXPECT_TRUE(r["added_effect"].is_null());
    EXPECT_FALSE(r.contains("after"));
  }
  {
    SCOPED_TRACE("hidden sliding friction");
    const json r = run_campaign(c, "hidden-friction", friction_data["measurements"]);
    std::cout << "[hidden friction] " << r["attribution"].dump() << "\n  added " << r["added_effect"].dump() << std::endl;
    EXPECT_TRUE(r["residual_significant"].get<bool>());
    ASSERT_EQ(r["attribution"]["chosen"], "sliding_friction") << r["attribution"].dump(2);
    EXPECT_LT(r["added_effect"]["value"].get<double>(), 0.3);  // lower than the calibrated 0.734
  }
  t::stop_server(server);
}

}  // namespace
