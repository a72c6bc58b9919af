// The validation loop on data with an undeclared effect (issues 6, 16): "measured" data made by
// `soilcal synth` with a hidden effect, run through the real service over HTTP as campaigns that
// validate a given parameter set on the direct shear test and the AoR. One server and one
// database per test: the base model's runs (same parameters, test and seed) are simulated once
// and reused by every campaign.
//
// CI (`HiddenEffects.*`, quick preset; SOILCAL_HIDDEN_PRESET=standard costs the same but fails
// on data seeds 111-113, docs/EVIDENCE.md): hidden bonds, nothing hidden, hidden sliding friction,
// and the nothing-hidden shear data with an AoR 25 deg off (no simulation of its own: every run it
// needs is in the cache). The full study of issue 16 (`HiddenEffectStudy.*`, disabled: 15-60 min
// of CPU) offers all five candidates on 3 specimens per normal stress; bench/hidden_effects.sh runs it, with
// SOILCAL_HIDDEN_DB (a database kept between runs) and SOILCAL_HIDDEN_DATA (a directory keeping
// the synthetic data).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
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

std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? v : fallback;
}

// The calibrated set under test: Table 6 (the paper's AoR calibration), JKR only.
const json kCalibrated = {
    {"soil_soil_static_friction", 0.734}, {"soil_soil_rolling_friction", 0.151}, {"jkr_surface_energy_J_m2", 0.33}};
const std::vector<std::string> kCiCandidates{"bonds", "surface_energy", "sliding_friction"};
const std::vector<std::string> kAllCandidates{"bonds", "surface_energy", "sliding_friction", "rolling_friction",
                                              "shear_modulus"};

// What was hidden: the catalogue's name for it and its value (empty: nothing).
struct Truth {
  std::string effect;
  double value = 0;
};

// `soilcal synth` data (kept in SOILCAL_HIDDEN_DATA when set, so a rerun does not redo it).
// Ten AoR specimens (a physical AoR test is cheap to repeat; the paper's was "conducted many
// times"): with three, even a model that is exactly right lands outside +- 1 measured sd in ~25 %
// of data sets (|t(2)| > 1.6 with 20 seeds after), with ten in ~3 % (|t(9)| > 2.6), and
// "the AoR stays within the measured sd" would test the draw, not the loop.
// SOILCAL_HIDDEN_SEED_OFFSET shifts every data seed: the same cases on other synthetic data
// (bench/hidden_effects.sh --seed-offset K), which the loop was not tuned to.
// SOILCAL_HIDDEN_PRESET runs data and campaigns on another rig preset (default quick).
std::string preset() { return env_or("SOILCAL_HIDDEN_PRESET", "quick"); }

json synthesize(const std::string& hidden, int case_seed, int specimens) {
  const int seed = case_seed + std::stoi(env_or("SOILCAL_HIDDEN_SEED_OFFSET", "0"));
  const std::string tag = (preset() == "quick" ? "" : preset() + "_") + hidden + "_s" + std::to_string(specimens) +
                          "_" + std::to_string(seed);
  const std::string keep = env_or("SOILCAL_HIDDEN_DATA", "");
  const std::filesystem::path kept = keep.empty() ? "" : std::filesystem::path(keep) / (tag + ".json");
  if (!keep.empty() && std::filesystem::exists(kept)) return json::parse(std::ifstream(kept));
  const std::string params =
      (std::filesystem::temp_directory_path() / ("soilcal_synth_base_" + std::to_string(getpid()) + ".json")).string();
  { std::ofstream(params) << kCalibrated.dump(); }
  const std::string cmd = std::string(SOILCAL_BINARY) + " synth --preset " + preset() + " --params " + params +
                          " --hidden " + hidden + " --specimens " + std::to_string(specimens) +
                          " --noise-kPa 1.5 --aor-replicates 10 --threads 2 --seed " + std::to_string(seed);
  const json out = json::parse(run_command(cmd));
  if (!keep.empty()) std::ofstream(kept) << out.dump();
  return out;
}

json run_campaign(httplib::Client& c, const std::string& name, const json& measurements,
                  const std::vector<std::string>& candidates) {
  const json spec = {{"name", name},
                     {"preset", preset()},
                     {"seed", 3},
                     {"calibrated_parameters", kCalibrated},
                     {"measurements", measurements},
                     {"plan", {{"validate", {{"candidates", candidates}}}}}};
  auto created = c.Post("/api/campaigns", spec.dump(), "application/json");
  if (!created || created->status != 201)
    throw std::runtime_error("POST failed: " + (created ? created->body : "no answer"));
  const std::string base = "/api/campaigns/" + std::to_string(json::parse(created->body)["id"].get<int>());
  json campaign;
  for (int i = 0; i < 18000; ++i) {  // up to an hour
    campaign = t::get(c, base);
    if (campaign["state"] != "running" && campaign["state"] != "queued") break;
    std::this_thread::sleep_for(200ms);
  }
  if (campaign["state"] != "done") throw std::runtime_error(name + " ended " + campaign.dump(2));
  json report = t::get(c, base + "/report");
  report["parameters_result"] = t::get(c, base + "/parameters");
  return report;
}

// One line per campaign for the log and docs/EVIDENCE.md's table.
void print_outcome(const std::string& name, const json& r) {
  const json& ev = r.value("evidence", json::object());
  std::cout << "[" << name << "] outcome " << r["outcome"] << ", failed " << r["failed_tests"].dump() << ", residual "
            << r["before"]["residual"]["tests"].dump() << "\n  reason "
            << r.value("attribution", json::object()).value("reason", "") << "\n  contenders "
            << ev.value("contenders", json::array()).dump() << "\n";
  for (const auto& k : ev.value("candidates", json::array()))
    std::cout << "  " << k["name"] << " value " << k["value"] << " at_bound " << k["at_bound"] << " gain "
              << k["gain_over_base"] << " dAICc " << k["delta_aicc"] << " explained " << k["explained_fraction"] << " "
              << k["explained_interval"] << " precision " << k["precision"]["worst_ratio"] << "\n";
  if (r.contains("after"))
    std::cout << "  added " << r["added_effect"]["name"] << " = " << r["added_effect"]["value"] << " interval "
              << r["added_effect"]["value_interval"].dump() << " misfit " << r["added_effect"]["misfit"].dump()
              << " curve noise " << r["added_effect"]["curve_noise"].dump() << ", rmse "
              << r["before"]["direct_shear"]["rmse_kPa"] << " -> " << r["after"]["direct_shear"]["rmse_kPa"]
              << " (noise floor " << r["after"]["direct_shear"]["rmse_floor_kPa"] << ", ratio at the floor "
              << r["direct_shear_rmse_ratio_at_floor"] << "), AoR after " << r["after"]["angle_of_repose"]["mean_deg"]
              << " within sd " << r["after"]["angle_of_repose"]["within_measured_sd"] << "\n";
  std::cout << "  validated " << r["validated"] << ": " << r["agreement_summary"] << "\n";
  std::cout << std::flush;
}

// Issue 16's rule: the right effect identified (value within 25 %, the DS RMSE down >= 3x, the
// AoR within the measured sd), nothing, or undetermined naming the truth; never a wrong effect
// identified, never a failing test reported as validated.
void expect_acceptable(const json& r, const Truth& truth) {
  const std::string outcome = r["outcome"].is_null() ? "" : r["outcome"].get<std::string>();
  // validated means agreement within the tolerances, not merely no significant residual
  EXPECT_EQ(r["validated"].get<bool>(), r["agreement"]["verdict"] == "agrees") << r["agreement_summary"];
  if (r["validated"].get<bool>() && r.contains("after")) {
    EXPECT_FALSE(r["after"]["residual"]["significant"].get<bool>());
  }
  if (!r["residual_significant"].get<bool>()) {
    EXPECT_EQ(outcome, "nothing_to_add");
    EXPECT_TRUE(r["added_effect"].is_null());
    return;
  }
  EXPECT_FALSE(r["validated"].get<bool>() && !r.contains("after")) << "a failing test reported as validated";
  if (truth.effect.empty()) {
    EXPECT_NE(outcome, "identified") << "an effect identified where none is hidden";
    return;
  }
  if (outcome == "identified") {
    ASSERT_EQ(r["attribution"]["chosen"], truth.effect) << "a wrong effect identified";
    EXPECT_NEAR(r["added_effect"]["value"].get<double>(), truth.value, 0.25 * truth.value);
    // the shear RMSE falls 3x where the shear test failed; where it agreed (a hidden surface
    // energy moves the AoR alone on the standard preset: RMSE 1.6 kPa at a 4.1 kPa noise floor,
    // no 3x to fall) it must agree after the recalibration too
    const auto failed = [](const json& tests) {
      return std::find(tests.begin(), tests.end(), "direct_shear") != tests.end();
    };
    if (failed(r["failed_tests"])) EXPECT_GE(r["direct_shear_rmse_ratio"].get<double>(), 3.0);
    else EXPECT_FALSE(failed(r["after"]["residual"]["failed_tests"])) << "the recalibration broke the shear test";
    EXPECT_TRUE(r["after"]["angle_of_repose"]["within_measured_sd"].get<bool>());
  } else {
    ASSERT_EQ(outcome, "undetermined") << r["attribution"].dump(2);
    const json& contenders = r["attribution"]["contenders"];
    EXPECT_NE(std::find(contenders.begin(), contenders.end(), truth.effect), contenders.end())
        << truth.effect << " not among " << contenders.dump();
  }
}

class Service {
 public:
  explicit Service(const std::string& tag) {
    const std::string fresh =
        (std::filesystem::temp_directory_path() / ("soilcal_" + tag + "_" + std::to_string(getpid()) + ".sqlite"))
            .string();
    db_ = env_or("SOILCAL_HIDDEN_DB", fresh);
    if (db_ == fresh)
      for (const char* s : {"", "-wal", "-shm"}) std::filesystem::remove(db_ + s);
    port_ = t::free_port();
    server_ = t::start_server(db_, port_);
    client_ = std::make_unique<httplib::Client>("127.0.0.1", port_);
    client_->set_read_timeout(30, 0);
    t::get(*client_, "/api/health");
  }
  ~Service() { t::stop_server(server_); }
  httplib::Client& client() { return *client_; }

 private:
  std::string db_;
  int port_ = 0;
  pid_t server_ = 0;
  std::unique_ptr<httplib::Client> client_;
};

constexpr double kHiddenBondStress_Pa = 2.5e5;
constexpr double kHiddenFriction = 0.1;  // the strength is flat in friction above ~0.2
// Issue 16's done-when: 3 specimens per normal stress. With 2 the measured means carry sd/sqrt(2)
// and the RMSE after a right recalibration sits on that floor (docs/EVIDENCE.md).
constexpr int kSpecimens = 3;

TEST(HiddenEffects, TheLoopFindsBondsFindsFrictionAddsNothingAndNeverPassesAWrongAor) {
  const json bonds_data = synthesize("bonds=" + std::to_string(kHiddenBondStress_Pa), 101, kSpecimens);
  const json none_data = synthesize("none", 102, kSpecimens);
  const json friction_data =
      synthesize("soil_soil_static_friction=" + std::to_string(kHiddenFriction), 103, kSpecimens);
  Service service("hidden");
  httplib::Client& c = service.client();
  {
    SCOPED_TRACE("hidden bonds");
    const json r = run_campaign(c, "hidden-bonds", bonds_data["measurements"], kCiCandidates);
    print_outcome("hidden bonds", r);
    EXPECT_TRUE(r["residual_significant"].get<bool>());
    expect_acceptable(r, {"bonds", kHiddenBondStress_Pa});
    // On few specimens and one seed per signature value the quick preset can leave bonds and less
    // surface energy within dAICc 6 (docs/EVIDENCE.md): the report says what would separate them.
    if (r["outcome"] == "undetermined") {
      EXPECT_FALSE(r["evidence"]["separations"].empty());
      EXPECT_FALSE(r["validated"].get<bool>());
      EXPECT_TRUE(r["added_effect"].is_null());
    } else {
      // Confirmed on fresh seeds, the bonded set replaces the given one; a confirmation rejects
      // even the right model at its alpha (hidden offset 10: joint p 0.025 at RMSE 21 -> 6 kPa),
      // and then both sets are offered and the choice is named undetermined.
      const json& result = r["parameters_result"];
      if (result.contains("parameters_choice")) {
        EXPECT_EQ(result["parameters_choice"].get<std::string>().rfind("undetermined", 0), 0u);
        EXPECT_EQ(result.value("recalibrated_parameters", json::object()).value("bonds_enabled", 0.0), 1.0);
        EXPECT_FALSE(r["failed_tests_after"].empty());
      } else {
        EXPECT_EQ(result["parameters"]["bonds_enabled"].get<double>(), 1.0);
      }
    }
  }
  {
    SCOPED_TRACE("nothing hidden");
    const json r = run_campaign(c, "hidden-none", none_data["measurements"], kCiCandidates);
    print_outcome("nothing hidden", r);
    EXPECT_FALSE(r["residual_significant"].get<bool>()) << r["before"]["residual"].dump(2);
    // a right model is never failed; whether it agrees depends on the preset's scatter (quick's
    // ~7 deg AoR seed sd cannot show agreement within 3 deg, standard's does)
    EXPECT_NE(r["agreement"]["verdict"], "fails");
    expect_acceptable(r, {});
    EXPECT_FALSE(r.contains("after"));
  }
  {
    SCOPED_TRACE("hidden sliding friction");
    const json r = run_campaign(c, "hidden-friction", friction_data["measurements"], kCiCandidates);
    print_outcome("hidden friction", r);
    EXPECT_TRUE(r["residual_significant"].get<bool>());
    expect_acceptable(r, {"sliding_friction", kHiddenFriction});
  }
  {
    // The shear data of the nothing-hidden soil with its AoR 25 deg higher (a hidden surface-energy
    // rise gave 39 deg on quick, issue 16; quick's AoR seed sd is ~6 deg; 25, not more, keeps
    // ten specimens inside the spec's 5-85 deg): the envelope agrees, the AoR does not. Scattered
    // specimens may leave even 30 deg not significant (three of them gave p 0.011 on one engine
    // build, 0.030 on another): then the AoR is undetermined, never agreeing. Bonds alone are offered: they do not
    // change the AoR (the heap forms none), so nothing explains it, and every run it needs is in the cache.
    SCOPED_TRACE("wrong AoR");
    json m = none_data["measurements"];
    for (auto& a : m["angle_of_repose"]["replicates_deg"]) {
      a = a.get<double>() + 25.0;
      ASSERT_LE(a.get<double>(), 85.0) << "the shifted data leave the spec's range: " << m.dump();
    }
    const json r = run_campaign(c, "wrong-aor", m, {"bonds"});
    print_outcome("wrong AoR", r);
    EXPECT_FALSE(r["validated"].get<bool>()) << "a wrong AoR reported as validated";
    const json& aor_verdict = r["agreement"]["tests"].back();
    EXPECT_EQ(aor_verdict["test"], "aor");
    if (r["residual_significant"].get<bool>()) {
      EXPECT_EQ(r["failed_tests"], json::array({"aor"}));
      EXPECT_EQ(r["outcome"], "unexplained");
      EXPECT_EQ(aor_verdict["verdict"], "fails");
    } else {
      EXPECT_EQ(aor_verdict["verdict"], "undetermined");
      EXPECT_NE(r["agreement_summary"].get<std::string>().find("aor undetermined"), std::string::npos);
    }
  }
}

// Issue 16's cases on the whole catalogue, 3 specimens per normal stress (bench/hidden_effects.sh).
struct StudyCase {
  std::string name, hidden;
  int seed = 0;
  Truth truth;
};

TEST(HiddenEffectStudy, DISABLED_EveryCaseEndsRightNothingOrUndeterminedWithTheTruth) {
  const std::vector<StudyCase> cases{
      {"bonds 6e4", "bonds=60000", 201, {"bonds", 6e4}},
      {"bonds 1.6e5", "bonds=160000", 202, {"bonds", 1.6e5}},
      {"surface energy 0.6", "jkr_surface_energy_J_m2=0.6", 203, {"surface_energy", 0.6}},
      {"rolling friction 0.25", "soil_soil_rolling_friction=0.25", 204, {"rolling_friction", 0.25}},
      {"nothing", "none", 205, {}},
      // within the quick preset's reach on 3 specimens (the four above end nothing_to_add there):
      // the loop then has to name the right effect or leave it undetermined
      {"bonds 3.5e5", "bonds=350000", 206, {"bonds", 3.5e5}},
      {"surface energy 0.8", "jkr_surface_energy_J_m2=0.8", 207, {"surface_energy", 0.8}},
  };
  const std::string only = env_or("SOILCAL_HIDDEN_CASE", "");
  Service service("hidden_study");
  for (const auto& k : cases) {
    if (!only.empty() && k.name.find(only) == std::string::npos) continue;
    SCOPED_TRACE(k.name);
    const json data = synthesize(k.hidden, k.seed, 3);
    const json r = run_campaign(service.client(), "study " + k.name, data["measurements"], kAllCandidates);
    print_outcome("study " + k.name, r);
    expect_acceptable(r, k.truth);
  }
}

}  // namespace
