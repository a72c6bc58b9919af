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

TEST(RunCli, AngleOfReposeQuickPresetWithPicture) {
  const auto tmp = std::filesystem::temp_directory_path();
  const auto svg = (tmp / "soilcal_heap.svg").string(), log = (tmp / "soilcal_heap_progress.txt").string();
  const auto vtk = tmp / "soilcal_heap_vtk";
  std::filesystem::remove_all(vtk);
  const auto [code, out] = run("run aor --preset quick --seed 7 --threads 1 --svg " + svg + " --vtk " + vtk.string(), log);
  ASSERT_EQ(code, 0) << out;
  // not a terminal: a line per phase and per 10 %, not one per progress report
  const std::string progress = slurp(log);
  EXPECT_LE(count(progress, "\n"), 20u) << progress;
  for (const char* phase : {"filling", "lifting", "settling", "measuring"}) EXPECT_NE(progress.find(phase), std::string::npos) << progress;
  EXPECT_EQ(progress.find('\r'), std::string::npos);
  // --vtk without --vtk-every: the state at the end of filling, lifting and settling
  const std::string pvd = slurp((vtk / "aor_particles.pvd").string());
  EXPECT_EQ(count(pvd, "<DataSet "), 3u) << pvd;
  EXPECT_NE(pvd.find("file=\"aor_particles_00002.vtu\""), std::string::npos) << pvd;
  EXPECT_TRUE(std::filesystem::exists(vtk / "aor_walls_00002.vtu"));
  EXPECT_NE(slurp((vtk / "aor_particles_00002.vtu").string()).find("Name=\"force_N\""), std::string::npos);
  const json r = json::parse(out);
  for (const char* key : {"aor_deg", "aor_sd_deg", "sectors_deg", "particles", "sim_time_s", "wall_s", "silhouette_deg"})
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
  const auto [code, out] = run("run shear --preset quick --seed 3 --normal-stress 100,200 --vtk " + vtk.string() + " --vtk-every 0.05");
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
  for (const char* key : {"normal_stress_kPa", "peak_shear_kPa", "residual_shear_kPa"}) EXPECT_TRUE(r["points"][0].contains(key)) << key;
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
