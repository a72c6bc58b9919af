// `soilcal run aor|shear` through the real binary: result JSON fields, the SVG picture, the
// ParaView files (--vtk), progress on a stderr that is not a terminal, errors.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace {
using nlohmann::json;

// stdout and the exit code; stderr goes to `stderr_file`
std::pair<int, std::string> run(const std::string& args, const std::string& stderr_file = "/dev/null") {
  FILE* pipe = popen((std::string(SOILCAL_BINARY) + " " + args + " 2>" + stderr_file).c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// `soilcal bench settle` on a small lattice: the columns form during the run, so the mean contact
// density over its steps is below the end's (900 pair and 100 floor contacts for 10^3 spheres).
TEST(RunCli, BenchSettleReportsTheMeanContactDensityOfItsSteps) {
  const auto [code, out] = run("bench settle --particles 1000 --steps 12000");
  ASSERT_EQ(code, 0) << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["pair_contacts"], 900);
  EXPECT_EQ(j["wall_contacts"], 100);
  const double pairs = j["mean_pair_contacts_per_particle"], walls = j["mean_wall_contacts_per_particle"];
  EXPECT_GT(pairs, 0.0);
  EXPECT_LT(pairs, 0.9);
  EXPECT_GT(walls, 0.0);
  EXPECT_LT(walls, 0.1);
}

TEST(RunCli, AngleOfReposeQuickPresetWithPicture) {
  const auto tmp = std::filesystem::temp_directory_path();
  const auto svg = (tmp / "soilcal_heap.svg").string(), log = (tmp / "soilcal_heap_progress.txt").string();
  const auto vtk = tmp / "soilcal_heap_vtk";
  std::filesystem::remove_all(vtk);
  const auto [code, out] =
      run("run aor --preset quick --seed 7 --threads 1 --svg " + svg + " --vtk " + vtk.string(), log);
  ASSERT_EQ(code, 0) << out;
  // not a terminal: a line per phase and per 10 %, not one per progress report
  const std::string progress = slurp(log);
  EXPECT_LE(count(progress, "\n"), 20u) << progress;
  for (const char* phase : {"filling", "lifting", "settling", "measuring"})
    EXPECT_NE(progress.find(phase), std::string::npos) << progress;
  EXPECT_EQ(progress.find('\r'), std::string::npos);
  // --vtk without --vtk-every: the state at the end of filling, lifting and settling
  const std::string pvd = slurp((vtk / "aor_particles.pvd").string());
  EXPECT_EQ(count(pvd, "<DataSet "), 3u) << pvd;
  EXPECT_NE(pvd.find("file=\"aor_particles_00002.vtu\""), std::string::npos) << pvd;
  EXPECT_TRUE(std::filesystem::exists(vtk / "aor_walls_00002.vtu"));
  EXPECT_NE(slurp((vtk / "aor_particles_00002.vtu").string()).find("Name=\"force_N\""), std::string::npos);
  const json r = json::parse(out);
  for (const char* key :
       {"aor_deg", "aor_sd_deg", "sectors_deg", "particles", "sim_time_s", "wall_s", "silhouette_deg"})
    EXPECT_TRUE(r.contains(key)) << key;
  EXPECT_EQ(r["sectors_deg"].size(), 8u);
  EXPECT_GT(r["aor_deg"].get<double>(), 5.0);
  EXPECT_LT(r["aor_deg"].get<double>(), 89.0);
  EXPECT_GT(r["particles"].get<int>(), 500);
  const std::string picture = slurp(svg);
  EXPECT_EQ(picture.rfind("<svg", 0) == 0 || picture.rfind("<?xml", 0) == 0, true) << picture.substr(0, 80);
  EXPECT_NE(picture.find("</svg>"), std::string::npos);
}

TEST(RunCli, DirectShearPointAndBadInput) {
  const auto vtk = std::filesystem::temp_directory_path() / "soilcal_shear_vtk";
  std::filesystem::remove_all(vtk);
  const auto [code, out] =
      run("run shear --preset quick --seed 3 --normal-stress 100,200 --vtk " + vtk.string() + " --vtk-every 0.05");
  ASSERT_EQ(code, 0) << out;
  // a series per normal stress, the box as its own files
  for (const char* stem : {"shear_100kPa", "shear_200kPa"}) {
    const std::string particles = slurp((vtk / (std::string(stem) + "_particles.pvd")).string());
    const std::string walls = slurp((vtk / (std::string(stem) + "_walls.pvd")).string());
    EXPECT_GT(count(particles, "<DataSet "), 3u) << stem;
    EXPECT_EQ(count(walls, "<DataSet "), count(particles, "<DataSet ")) << stem;
  }
  const json r = json::parse(out);
  ASSERT_EQ(r["points"].size(), 2u);
  for (const char* key : {"normal_stress_kPa", "peak_shear_kPa", "residual_shear_kPa"})
    EXPECT_TRUE(r["points"][0].contains(key)) << key;
  EXPECT_TRUE(r.contains("cohesion_kPa"));
  EXPECT_TRUE(r.contains("friction_angle_deg"));
  EXPECT_GT(r["points"][1]["peak_shear_kPa"].get<double>(), r["points"][0]["peak_shear_kPa"].get<double>());

  const auto params = (std::filesystem::temp_directory_path() / "soilcal_bad_params.json").string();
  std::ofstream(params) << R"({"soil_soil_static_friction": -1})";
  EXPECT_EQ(run("run aor --preset quick --params " + params).first, 2);
  EXPECT_EQ(run("run aor --preset huge").first, 2);
  EXPECT_EQ(run("run shear --normal-stress -5").first, 2);
  EXPECT_EQ(run("run aor --vtk /proc/soilcal_no").first, 2);  // a directory that cannot be made
  EXPECT_EQ(run("run aor --vtk /tmp --vtk-every 0").first, 2);
  EXPECT_EQ(run("run aor --threads 0").first, 2);
}

}  // namespace

// `soilcal run tillage` (issue 18): an STL tool in millimetres on a campaign's result document
// (parameters under "parameters"), the forces, the picture and the ParaView files; a depth below
// the bin and a bad STL are refused naming them.
TEST(RunCli, TillageWithAnStlToolOnACampaignResult) {
  const auto tmp = std::filesystem::temp_directory_path() / ("soilcal_tillage_cli_" + std::to_string(getpid()));
  std::filesystem::create_directories(tmp);
  const std::string stl = (tmp / "plate.stl").string(), result = (tmp / "result.json").string(),
                    svg = (tmp / "tillage.svg").string(), vtk = (tmp / "vtk").string();
  {
    // a vertical plate 8 mm thick, 30 mm wide, 80 mm high, leading face at x = 0 (mm)
    std::ofstream f(stl);
    const double v[8][3] = {{-8, -15, 0},  {0, -15, 0},  {0, 15, 0},  {-8, 15, 0},
                            {-8, -15, 80}, {0, -15, 80}, {0, 15, 80}, {-8, 15, 80}};
    const int t[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                          {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
    f << "solid plate\n";
    for (const auto& tri : t) {
      f << "facet normal 0 0 0\nouter loop\n";
      for (int k : tri) f << "vertex " << v[k][0] << ' ' << v[k][1] << ' ' << v[k][2] << '\n';
      f << "endloop\nendfacet\n";
    }
    f << "endsolid plate\n";
    std::ofstream(result) << R"({"parameters": {"soil_soil_static_friction": 0.5}, "verified": true})";
  }
  const auto [code, out] = run("run tillage --tool " + stl + " --tool-scale 0.001 --params " + result +
                               " --depth-m 0.025 --svg " + svg + " --vtk " + vtk);
  ASSERT_EQ(code, 0) << out;
  const json j = json::parse(out);
  EXPECT_TRUE(j["ok"]);
  EXPECT_GT(j["draft_N"]["mean"].get<double>(), 0.5);  // a plate across the track pushes soil
  EXPECT_GT(j["series"].size(), 5u);
  EXPECT_EQ(j["tool"], stl);
  EXPECT_NE(slurp(svg).find("<svg"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(vtk + "/tillage_pulling_tool.vtk")) << "the tool at the end of the pull";
  EXPECT_TRUE(std::filesystem::exists(vtk + "/tillage_filling_particles.vtk")) << "the soil after the fill";

  const std::string err = (tmp / "err.txt").string();
  EXPECT_EQ(run("run tillage --depth-m 0.5", err).first, 2);
  EXPECT_NE(slurp(err).find("working_depth_m"), std::string::npos) << slurp(err);
  std::ofstream(stl) << "solid broken\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nendloop\nendfacet\nendsolid\n";
  EXPECT_EQ(run("run tillage --tool " + stl, err).first, 2);
  EXPECT_NE(slurp(err).find("plate.stl"), std::string::npos) << slurp(err);
  std::filesystem::remove_all(tmp);
}
