// ParaView output of a rig run (what `soilcal run aor --vtk DIR --vtk-every S` writes): a short
// AoR run with clumps, observed every 0.1 s into a VtkSeries, read back: the .pvd collections
// list every frame in time order, each .vtu has the particle count and the arrays, the last
// frame is the measured heap, and the tube file shows the tube lifted clear of it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>
#include <unistd.h>

#include "core/rigs/aor_rig.hpp"
#include "core/rigs/presets.hpp"
#include "core/vtk_writer.hpp"

namespace soilcal::core {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The values of the DataArray named `name` (the unnamed one: `Points`), and its component count.
struct Array {
  int components = 1;
  std::vector<double> values;
};
Array data_array(const std::string& vtu, const std::string& name) {
  const auto at = name.empty() ? vtu.find("<DataArray", vtu.find("<Points>")) : vtu.find("Name=\"" + name + "\"");
  if (at == std::string::npos || (name.empty() && vtu.find("<Points>") == std::string::npos)) return {};
  const auto tag_end = vtu.find('>', at), end = vtu.find("</DataArray>", tag_end);
  const std::string tag = vtu.substr(at, tag_end - at);
  Array a;
  std::smatch m;
  if (std::regex_search(tag, m, std::regex("NumberOfComponents=\"(\\d+)\""))) a.components = std::stoi(m[1]);
  std::istringstream body(vtu.substr(tag_end + 1, end - tag_end - 1));
  for (double v; body >> v;) a.values.push_back(v);
  return a;
}

long attribute(const std::string& xml, const std::string& name) {
  std::smatch m;
  return std::regex_search(xml, m, std::regex(name + "=\"(\\d+)\"")) ? std::stol(m[1]) : -1;
}

struct PvdFrame {
  double time_s;
  std::string file;
};
std::vector<PvdFrame> read_pvd(const std::filesystem::path& p) {
  const std::string text = slurp(p);
  std::vector<PvdFrame> frames;
  const std::regex entry("<DataSet timestep=\"([^\"]+)\"[^>]*file=\"([^\"]+)\"/>");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), entry); it != std::sregex_iterator(); ++it)
    frames.push_back({std::stod((*it)[1]), (*it)[2]});
  return frames;
}

TEST(VtkOutput, AorTimeSeriesReadsBack) {
  AorSpec spec = aor_preset(Preset::quick, ShapeMix::equal_thirds());
  spec.fill_height_m = 0.04;  // a small heap: a few hundred bodies, a few seconds
  const auto dir = std::filesystem::temp_directory_path() / ("soilcal_vtk_test_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  VtkSeries series(dir, "aor");
  RunControl control;
  control.observe_every_s = 0.1;
  std::vector<std::string> phase_ends;
  control.observer = [&](const Observation& o) {
    if (o.phase_end) phase_ends.emplace_back(o.phase);
    series.write(o.world);
  };
  const AorResult r = run_aor(spec, pb_center(), 3, control);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_GT(r.clump_count, 0u);
  EXPECT_EQ(phase_ends, (std::vector<std::string>{"filling", "lifting", "settling"}));

  const auto frames = read_pvd(series.particles_pvd()), wall_frames = read_pvd(series.walls_pvd());
  // a frame every 0.1 s of the run (a phase end may fall on one), and the last is the end
  ASSERT_GE(frames.size(), static_cast<std::size_t>(std::floor(r.sim_time_s / 0.1)));
  ASSERT_LE(frames.size(), static_cast<std::size_t>(std::floor(r.sim_time_s / 0.1)) + 3);
  EXPECT_EQ(frames.size(), series.frame_count());
  ASSERT_EQ(wall_frames.size(), frames.size());
  for (std::size_t i = 1; i < frames.size(); ++i) EXPECT_GT(frames[i].time_s, frames[i - 1].time_s) << i;
  EXPECT_NEAR(frames.front().time_s, 0.1, r.time_step_s);
  EXPECT_NEAR(frames.back().time_s, r.sim_time_s, 1e-9);

  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::string vtu = slurp(dir / frames[i].file);
    ASSERT_EQ(attribute(vtu, "NumberOfPoints"), static_cast<long>(r.sphere_count)) << frames[i].file;
    for (const auto& [name, components] : std::vector<std::pair<std::string, int>>{
             {"", 3}, {"radius_m", 1}, {"velocity_m_s", 3}, {"force_N", 3}, {"id", 1}, {"clump_id", 1}}) {
      const Array a = data_array(vtu, name);
      EXPECT_EQ(a.components, components) << frames[i].file << " " << name;
      EXPECT_EQ(a.values.size(), components * r.sphere_count) << frames[i].file << " " << name;
    }
  }
  // the last frame is the state the heap was measured on
  const std::string last = slurp(dir / frames.back().file);
  const Array points = data_array(last, ""), radius = data_array(last, "radius_m"), clump = data_array(last, "clump_id");
  std::vector<Vec3> written;
  for (std::size_t i = 0; i + 2 < points.values.size(); i += 3) written.push_back({points.values[i], points.values[i + 1], points.values[i + 2]});
  std::vector<Vec3> measured = r.positions_m;
  auto by_xyz = [](const Vec3& a, const Vec3& b) { return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z); };
  std::sort(written.begin(), written.end(), by_xyz);
  std::sort(measured.begin(), measured.end(), by_xyz);
  ASSERT_EQ(written.size(), measured.size());
  for (std::size_t i = 0; i < written.size(); ++i) ASSERT_LT(norm(written[i] - measured[i]), 1e-9) << i;
  EXPECT_NEAR(*std::max_element(radius.values.begin(), radius.values.end()),
              *std::max_element(r.radii_m.begin(), r.radii_m.end()), 1e-12);
  // every clump is one body id, shared by its member spheres; free spheres are -1
  std::set<long> bodies;
  std::size_t free_spheres = 0;
  for (double c : clump.values) {
    if (c < 0) ++free_spheres;
    else bodies.insert(std::lround(c));
  }
  EXPECT_EQ(bodies.size(), r.clump_count);
  EXPECT_EQ(free_spheres + bodies.size(), r.particles);

  // walls: the plate (the first quad) and the tube, at the plate at first and lifted at the end
  auto tube_bottom_m = [&](const std::string& file) {
    const std::string vtu = slurp(dir / file);
    EXPECT_GT(attribute(vtu, "NumberOfCells"), 8) << file;
    EXPECT_EQ(data_array(vtu, "wall").values.size(), static_cast<std::size_t>(attribute(vtu, "NumberOfCells"))) << file;
    const Array p = data_array(vtu, "");
    double bottom = 1e300;
    for (std::size_t i = 4 * 3; i + 2 < p.values.size(); i += 3) bottom = std::min(bottom, p.values[i + 2]);
    return bottom;
  };
  EXPECT_NEAR(tube_bottom_m(wall_frames.front().file), 0.0, 1e-9);
  EXPECT_NEAR(tube_bottom_m(wall_frames.back().file), r.lift_time_s * spec.lift_speed_m_s, 1e-6);
  EXPECT_GT(r.lift_time_s * spec.lift_speed_m_s, r.heap_height_m);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace soilcal::core
