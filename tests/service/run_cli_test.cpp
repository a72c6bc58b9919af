// `soilcal run aor|shear` through the real binary: result JSON fields, the SVG picture, errors.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace {
using nlohmann::json;

std::pair<int, std::string> run(const std::string& args) {
  FILE* pipe = popen((std::string(SOILCAL_BINARY) + " " + args + " 2>/dev/null").c_str(), "r");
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

TEST(RunCli, AngleOfReposeQuickPresetWithPicture) {
  const auto svg = (std::filesystem::temp_directory_path() / "soilcal_heap.svg").string();
  const auto [code, out] = run("run aor --preset quick --seed 7 --svg " + svg);
  ASSERT_EQ(code, 0) << out;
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
  const auto [code, out] = run("run shear --preset quick --seed 3 --normal-stress 100,200");
  ASSERT_EQ(code, 0) << out;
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
}

}  // namespace
