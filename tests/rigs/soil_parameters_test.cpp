// SoilParameters: Table 6 defaults, PB levels and allowed ranges, conversion to engine
// materials, and the paper-preset radius from paper Eq. 14.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/material.hpp"
#include "core/rigs/presets.hpp"
#include "core/rigs/soil_parameters.hpp"
#include "core/time_step.hpp"

namespace soilcal::core {
namespace {

const nlohmann::json& tables() {
  static const nlohmann::json t = [] {
    std::filesystem::path dir;
    if (const char* env = std::getenv("SOILCAL_SEED_DIR")) dir = env;
    else dir = std::filesystem::path(SOILCAL_SOURCE_DIR) / ".." / "shared" / "seed";
    std::ifstream in(dir / "paper_tables.json");
    if (!in) throw std::runtime_error("cannot open " + (dir / "paper_tables.json").string());
    return nlohmann::json::parse(in);
  }();
  return t;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SoilParameters, DefaultsAreTable6) {
  const SoilParameters p;
  for (const auto& [name, value] : tables().at("calibrated_table_6").items()) {
    if (!find_parameter(name)) continue;  // time steps and AoR results are not parameters
    EXPECT_DOUBLE_EQ(get_parameter(p, name), value.get<double>()) << name;
  }
  EXPECT_NO_THROW(p.validate());
}

TEST(SoilParameters, PbLevelsMatchPaperTable1) {
  const auto& levels = tables().at("pb_levels");
  int n = 0;
  for (const auto& [factor, level] : levels.items()) {
    const auto info = find_parameter(factor);
    ASSERT_TRUE(info) << factor;
    EXPECT_EQ(info->name, level.at("name").get<std::string>());
    EXPECT_DOUBLE_EQ(info->pb_low, level.at("low").get<double>()) << factor;
    EXPECT_DOUBLE_EQ(info->pb_high, level.at("high").get<double>()) << factor;
    const SoilParameters lo = at_pb_level({}, factor, -1.0), hi = at_pb_level({}, factor, 1.0);
    EXPECT_DOUBLE_EQ(get_parameter(lo, factor), level.at("low").get<double>());
    EXPECT_DOUBLE_EQ(get_parameter(hi, factor), level.at("high").get<double>());
    EXPECT_NO_THROW(lo.validate());
    EXPECT_NO_THROW(hi.validate());  // the PB high level of A (nu = 0.5) is allowed
    ++n;
  }
  EXPECT_EQ(n, 9);
}

TEST(SoilParameters, ErrorsNameTheFieldAndTheRange) {
  SoilParameters p;
  const std::string m1 = message_of([&] { set_parameter(p, "soil_soil_static_friction", -0.1); });
  EXPECT_NE(m1.find("soil_soil_static_friction"), std::string::npos) << m1;
  EXPECT_NE(m1.find("[0, 10]"), std::string::npos) << m1;
  const std::string m2 = message_of([&] { set_parameter(p, "soil_friction", 0.5); });
  EXPECT_NE(m2.find("unknown parameter 'soil_friction'"), std::string::npos) << m2;
  EXPECT_NE(m2.find("jkr_surface_energy_J_m2"), std::string::npos) << m2;  // lists the known names
  p.poisson_ratio = 0.6;
  const std::string m3 = message_of([&] { p.validate(); });
  EXPECT_NE(m3.find("poisson_ratio = 0.6"), std::string::npos) << m3;
  EXPECT_NE(m3.find("[0, 0.5]"), std::string::npos) << m3;
  p = SoilParameters{};
  p.soil_steel_restitution = 0.0;
  const std::string m4 = message_of([&] { p.validate(); });
  EXPECT_NE(m4.find("soil_steel_restitution"), std::string::npos) << m4;
  EXPECT_NE(m4.find("(0, 1]"), std::string::npos) << m4;
  set_parameter(p, "D", 0.45);  // factor letters work too
  EXPECT_DOUBLE_EQ(p.soil_soil_static_friction, 0.45);
}

// bonds_enabled: a 0/1 switch in the parameter table (the service fills parameter sets from it)
TEST(SoilParameters, BondsSwitch) {
  SoilParameters p;
  EXPECT_EQ(p.bonds_enabled, 0.0);  // JKR only, as the paper's AoR calibration
  EXPECT_FALSE(p.bonds());
  const auto info = find_parameter("bonds_enabled");
  ASSERT_TRUE(info);
  EXPECT_TRUE(info->is_switch);
  EXPECT_EQ(info->min, 0.0);
  EXPECT_EQ(info->max, 1.0);
  bool listed = false;
  for (const ParameterInfo& i : parameter_table()) listed = listed || i.name == "bonds_enabled";
  EXPECT_TRUE(listed);
  set_parameter(p, "bonds_enabled", 1.0);
  EXPECT_TRUE(p.bonds());
  EXPECT_NO_THROW(p.validate());  // Table 6 bond values are all > 0
  const std::string m1 = message_of([&] { set_parameter(p, "bonds_enabled", 0.5); });
  EXPECT_NE(m1.find("bonds_enabled = 0.5"), std::string::npos) << m1;
  EXPECT_NE(m1.find("{0, 1}"), std::string::npos) << m1;
  EXPECT_EQ(p.bonds_enabled, 1.0);  // unchanged by the refused set
  p.bonds_enabled = 2.0;
  const std::string m2 = message_of([&] { p.validate(); });
  EXPECT_NE(m2.find("bonds_enabled = 2"), std::string::npos) << m2;
  // a zero bond stiffness is fine while bonds are off, an error naming the field once they are on
  p = SoilParameters{};
  p.bond_shear_stiffness_N_m3 = 0.0;
  EXPECT_NO_THROW(p.validate());
  p.bonds_enabled = 1.0;
  const std::string m3 = message_of([&] { p.validate(); });
  EXPECT_NE(m3.find("bond_shear_stiffness_N_m3 = 0"), std::string::npos) << m3;
  EXPECT_NE(m3.find("bonds_enabled = 1"), std::string::npos) << m3;
  p = SoilParameters{};
  p.bonds_enabled = 1.0;
  p.bond_critical_normal_stress_Pa = 0.0;
  EXPECT_NE(message_of([&] { p.validate(); }).find("bond_critical_normal_stress_Pa"), std::string::npos);
}

TEST(SoilParameters, EngineMaterials) {
  SoilParameters p;
  const Material soil = soil_material(p);
  EXPECT_DOUBLE_EQ(soil.youngs_modulus_Pa, 2.0 * 3e7 * 1.4);  // E = 2 G (1 + nu)
  EXPECT_NEAR(shear_modulus_Pa(soil), 3e7, 1e-6);
  EXPECT_DOUBLE_EQ(soil.density_kg_m3, 2650.0);
  p.poisson_ratio = 0.5;
  EXPECT_NO_THROW(validate(soil_material(p)));  // capped below 0.5 for the engine
  EXPECT_DOUBLE_EQ(soil_material(p).youngs_modulus_Pa, 2.0 * 3e7 * 1.5);
  const Material steel = steel_65mn();
  EXPECT_DOUBLE_EQ(steel.youngs_modulus_Pa, 2.06e11);
  EXPECT_DOUBLE_EQ(steel.poisson_ratio, 0.3);
  EXPECT_DOUBLE_EQ(steel.density_kg_m3, 7850.0);
  const PairProperties ss = soil_soil_properties(SoilParameters{}, 2.0);
  EXPECT_DOUBLE_EQ(ss.sliding_friction, 0.734);
  EXPECT_DOUBLE_EQ(ss.rolling_friction, 0.151);
  EXPECT_DOUBLE_EQ(ss.surface_energy_J_m2, 0.66);
  const PairProperties st = soil_steel_properties(SoilParameters{});
  EXPECT_DOUBLE_EQ(st.sliding_friction, 0.6);
  EXPECT_DOUBLE_EQ(st.rolling_friction, 0.2);
  EXPECT_DOUBLE_EQ(st.surface_energy_J_m2, 0.0);
}

// Paper Eq. 14 solved for R: the AoR step 1.5e-4 s at the PB centre G = 3e6 Pa and the DS step
// 4.76e-5 s at G = 3e7 Pa both give R = 1.5 mm (presets.hpp).
TEST(Presets, PaperRadiusFromRayleighStep) {
  const double r_aor = radius_from_rayleigh_step_m(1.5e-4, 2650, 3e6, 0.4);
  const double r_ds = radius_from_rayleigh_step_m(4.76e-5, 2650, 3e7, 0.4);
  EXPECT_NEAR(r_aor, 1.51e-3, 0.01e-3);
  EXPECT_NEAR(r_ds, 1.52e-3, 0.01e-3);
  EXPECT_NEAR(paper_particle_radius_m, 0.5 * (r_aor + r_ds), 0.03e-3);
  EXPECT_NEAR(rayleigh_time_step_s(r_aor, 2650, 3e6, 0.4), 1.5e-4, 1e-12);  // round trip
}

TEST(Presets, QuickKeepsThePaperBondNumber) {
  const AorSpec quick = aor_preset(Preset::quick), paper = aor_preset(Preset::paper);
  EXPECT_DOUBLE_EQ(paper.surface_energy_scale, 1.0);
  // Bo ~ gamma / (rho g R^2): gamma_quick / R_quick^2 == gamma_paper / R_paper^2
  const double rq = quick.sizes.radii_m[1], rp = paper.sizes.radii_m[1];
  EXPECT_NEAR(quick.surface_energy_scale / (rq * rq), 1.0 / (rp * rp), 1e-9 / (rp * rp));
  EXPECT_DOUBLE_EQ(quick.cylinder_diameter_m, 0.080);
  EXPECT_DOUBLE_EQ(paper.cylinder_height_m, 0.250);
  EXPECT_DOUBLE_EQ(paper.lift_speed_m_s, 0.1);
  const PresetReport rq_report = describe_aor(quick, SoilParameters{});
  const PresetReport rp_report = describe_aor(paper, SoilParameters{});
  EXPECT_GT(rq_report.particles, 500u);
  EXPECT_LT(rq_report.particles, 3000u);
  EXPECT_GT(rp_report.particles, 15 * rq_report.particles);
  EXPECT_LT(rq_report.expected_wall_s, 10.0);
  EXPECT_NE(rq_report.notes.find("particles"), std::string::npos);
  EXPECT_THROW(preset_from_name("fast"), std::invalid_argument);
  const PresetReport ds = describe_shear(shear_preset(Preset::quick), SoilParameters{}, 100e3);
  EXPECT_GT(ds.particles, 500u);
  EXPECT_LT(ds.particles, 2000u);
  EXPECT_LT(ds.time_step_s, ds.rayleigh_time_step_s * 0.25);  // the stress limit is tighter
  EXPECT_NE(ds.notes.find("100 kPa"), std::string::npos) << ds.notes;
  EXPECT_EQ(preset_from_name("paper"), Preset::paper);
}

// The presets are points of one coarse graining (docs/RESOLUTION.md): the standard preset keeps
// the adhesive force ~ d^2 (gamma ~ R), quick keeps the Bond number (gamma ~ R^2), paper is 1.
TEST(Presets, AreOneCoarseGrainingAtThreeRadii) {
  for (Preset p : {Preset::quick, Preset::standard, Preset::paper}) {
    SCOPED_TRACE(std::string(preset_name(p)));
    EXPECT_EQ(preset_from_name(preset_name(p)), p);
    const CoarseGraining g = aor_coarse_graining(p);
    const AorSpec s = aor_preset(p);
    EXPECT_EQ(s.preset, preset_name(p));
    EXPECT_NEAR(s.sizes.radii_m[1], g.radius_m, 1e-15);
    EXPECT_NEAR(s.surface_energy_scale, std::pow(g.radius_m / paper_particle_radius_m, g.gamma_exponent), 1e-12);
    EXPECT_EQ(s.response, g.response);
    // a particle at 2 % of sqrt(g d) settles: KE threshold ~ R^4
    const double r = g.radius_m, m = 2650.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    EXPECT_NEAR(s.fill_settle.ke_per_particle_J, 0.5 * m * 0.0004 * 9.81 * 2.0 * r,
                1e-9 * s.fill_settle.ke_per_particle_J);
  }
  EXPECT_DOUBLE_EQ(aor_coarse_graining(Preset::standard).gamma_exponent, 1.0);
  // the fine direct shear rig: 1.05 mm spheres at the preset's exponent
  const ShearSpec fine = shear_preset(Preset::standard, ShearResolution::fine);
  EXPECT_NEAR(fine.sizes.radii_m[1], fine_shear_particle_radius_m, 1e-15);
  EXPECT_NEAR(fine.surface_energy_scale,
              std::pow(fine_shear_particle_radius_m / paper_particle_radius_m,
                       aor_coarse_graining(Preset::standard).gamma_exponent),
              1e-12);
  EXPECT_EQ(fine.preset, "standard+fine");
  EXPECT_EQ(shear_preset(Preset::quick, shear_resolution_from_name("preset")).sizes.radii_m,
            shear_preset(Preset::quick).sizes.radii_m);
  EXPECT_THROW(shear_resolution_from_name("coarse"), std::invalid_argument);
  EXPECT_EQ(aor_coarse_graining(Preset::quick).response, HeapEstimator::sectors);
  EXPECT_EQ(aor_coarse_graining(Preset::standard).response, HeapEstimator::envelope);
  // the coarse graining at any radius: the quick preset's spec is the 4 mm, K = 2 point
  const AorSpec at4 = aor_spec_at({quick_particle_radius_m, 2.0, HeapEstimator::sectors});
  EXPECT_EQ(at4.surface_energy_scale, aor_preset(Preset::quick).surface_energy_scale);
  EXPECT_EQ(at4.cylinder_facets, 36);
  EXPECT_EQ(aor_spec_at({2.0e-3, 1.0, HeapEstimator::envelope}).cylinder_facets, 48);
  EXPECT_THROW(aor_spec_at({20e-3, 1.0, HeapEstimator::envelope}), std::invalid_argument);
  EXPECT_THROW(aor_spec_at({3e-3, -1.0, HeapEstimator::envelope}), std::invalid_argument);
  EXPECT_EQ(heap_estimator_from_name("views"), HeapEstimator::views);
  EXPECT_THROW(heap_estimator_from_name("mean"), std::invalid_argument);
}

}  // namespace
}  // namespace soilcal::core
