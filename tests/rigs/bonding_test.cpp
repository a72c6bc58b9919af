// Bonds as part of the soil model (core/rigs/bonding.hpp): the coarse-preset scaling, the
// time-step check before simulating, and form_soil_bonds on a small packed pair of layers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/rigs/bonding.hpp"
#include "core/rigs/presets.hpp"
#include "core/rigs/shear_rig.hpp"

namespace soilcal::core {
namespace {

SoilParameters bonded(double critical_Pa, double stiffness_N_m3) {
  SoilParameters p;
  p.bonds_enabled = 1.0;
  p.bond_critical_normal_stress_Pa = p.bond_critical_shear_stress_Pa = critical_Pa;
  p.bond_normal_stiffness_N_m3 = p.bond_shear_stiffness_N_m3 = stiffness_N_m3;
  return p;
}

TEST(Bonding, CoarsePresetScalesTheDiskRadiusOnly) {
  const SoilParameters p = bonded(2e4, 5e6);
  EXPECT_DOUBLE_EQ(bond_length_scale(paper_particle_radius_m), 1.0);
  const double s = bond_length_scale(quick_shear_particle_radius_m);
  EXPECT_NEAR(s, 2.0 / 1.5, 1e-12);
  const BondProperties b = soil_bond_properties(p, s);
  EXPECT_NEAR(b.disk_radius_m, 5e-3 * 2.0 / 1.5, 1e-15);  // geometric similarity
  EXPECT_DOUBLE_EQ(b.critical_normal_stress_Pa, 2e4);     // stress similarity
  EXPECT_DOUBLE_EQ(b.critical_shear_stress_Pa, 2e4);
  EXPECT_DOUBLE_EQ(b.normal_stiffness_N_m3, 5e6);
  EXPECT_DOUBLE_EQ(b.shear_stiffness_N_m3, 5e6);
  // the bond strength relative to a particle's cross-section, sigma_max pi R_b^2 / R^2, is the
  // same on both presets (cohesion ~ sigma_max (R_b/R)^2 does not depend on R)
  const BondProperties bp = soil_bond_properties(p, 1.0);
  EXPECT_NEAR(b.disk_radius_m / quick_shear_particle_radius_m, bp.disk_radius_m / paper_particle_radius_m, 1e-12);
}

TEST(Bonding, TimeStepCheckRefusesStiffBondsBeforeSimulating) {
  const ShearSpec spec = shear_preset(Preset::quick);
  const double s = bond_length_scale(quick_shear_particle_radius_m);
  // 5e7 N/m^3 (the catalogue's first choice): the twist mode S_t J against the small moment of
  // inertia of a sphere narrower than its disk (R_b = 3.3 R) is too fast for the quick step
  const auto refused = check_soil_bonds(bonded(2e4, 5e7), s, spec.sizes.min_radius_m(), 8.5e-6);
  ASSERT_TRUE(refused);
  EXPECT_NE(refused->find("bond.shear_stiffness_N_m3 = 5e+07"), std::string::npos) << *refused;
  EXPECT_NE(refused->find("too stiff for the time step"), std::string::npos) << *refused;
  EXPECT_NE(refused->find("R_b = 0.00666667"), std::string::npos) << *refused;  // says what was applied
  EXPECT_FALSE(check_soil_bonds(bonded(2e4, 5e6), s, spec.sizes.min_radius_m(), 9.5e-6));
  EXPECT_FALSE(check_soil_bonds(bonded(2e4, 5e7), s, spec.sizes.min_radius_m(), 2.0e-6));  // a finer step carries it
  EXPECT_FALSE(
      check_soil_bonds(SoilParameters{}, s, spec.sizes.min_radius_m(), 8.5e-6));  // bonds off: nothing to check
  SoilParameters bad = bonded(2e4, 5e6);
  bad.bond_disk_radius_m = 0.0;
  EXPECT_THROW(check_soil_bonds(bad, s, spec.sizes.min_radius_m(), 8.5e-6), std::invalid_argument);

  // the rig shortens its step for a stiff set (StiffBondsShortenTheStepInsteadOfFailing), up to
  // 0.8^10 = 0.11 x; beyond that it returns the refusal in its result, at once (no filling),
  // naming the field
  const ShearResult r = run_shear(shear_preset(Preset::quick), bonded(2e4, 1e12), 100e3, 1);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("bond.shear_stiffness_N_m3"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("100000 Pa"), std::string::npos) << r.error;
  EXPECT_EQ(r.steps, 0u);
  EXPECT_EQ(r.bonds_formed, 0u);
  // bad bond parameters are refused as input, naming the field
  SoilParameters zero = bonded(2e4, 5e6);
  zero.bond_normal_stiffness_N_m3 = 0.0;
  try {
    run_shear(shear_preset(Preset::quick), zero, 100e3, 1);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bond_normal_stiffness_N_m3 = 0"), std::string::npos) << e.what();
  }
}

TEST(Bonding, FormsSoilBondsOnlyWithinTheContactRadius) {
  WorldSettings ws;
  ws.gravity_m_s2 = {0, 0, 0};
  ws.time_step_s = 2e-6;  // below the steel sphere's Rayleigh step
  World w(ws);
  const SoilParameters p = bonded(2e4, 5e6);
  const MaterialId soil = w.add_material(soil_material(p));
  const MaterialId steel = w.add_material(steel_65mn());
  w.set_pair_properties(soil, soil, soil_soil_properties(p));
  w.set_pair_properties(soil, steel, soil_steel_properties(p));
  w.set_pair_properties(steel, steel, soil_steel_properties(p));
  const double r = 2e-3;
  // a row of soil spheres 2.1 r apart (within 1.1 x 2r), one 2.3 r further (outside), one steel sphere
  for (int k = 0; k < 4; ++k) w.add_sphere({.position_m = {2.1 * r * k, 0, 0}, .radius_m = r, .material = soil});
  w.add_sphere({.position_m = {2.1 * r * 3 + 2.3 * r, 0, 0}, .radius_m = r, .material = soil});
  w.add_sphere({.position_m = {0, 2.05 * r, 0}, .radius_m = r, .material = steel});
  w.initialize();
  SoilParameters off = p;
  off.bonds_enabled = 0.0;
  const BondingReport none = form_soil_bonds(w, off, soil, 1.0);
  EXPECT_FALSE(none.enabled);
  EXPECT_EQ(none.formed, 0u);
  EXPECT_EQ(w.intact_bond_count(), 0u);
  const BondingReport rep = form_soil_bonds(w, p, soil, 4.0 / 3.0);
  ASSERT_TRUE(rep.ok()) << rep.error;
  EXPECT_TRUE(rep.enabled);
  EXPECT_EQ(rep.formed, 3u);  // the three gaps of 0.1 r; not the 0.3 r gap, not the steel sphere
  EXPECT_EQ(w.intact_bond_count(), 3u);
  EXPECT_NEAR(rep.properties.disk_radius_m, 5e-3 * 4.0 / 3.0, 1e-15);
  EXPECT_DOUBLE_EQ(rep.contact_radius_factor, 1.1);
  // too stiff for this step: an error saying what was applied, nothing formed, no throw
  SoilParameters stiff = bonded(2e4, 1e9);
  stiff.bond_contact_radius_factor = 1.2;
  const BondingReport bad = form_soil_bonds(w, stiff, soil, 4.0 / 3.0);
  EXPECT_FALSE(bad.ok());
  EXPECT_NE(bad.error.find("refused"), std::string::npos) << bad.error;
  EXPECT_NE(bad.error.find("stiffness_N_m3 = 1e+09"), std::string::npos) << bad.error;
  EXPECT_EQ(w.intact_bond_count(), 3u);
}

}  // namespace
}  // namespace soilcal::core

namespace soilcal::core {
namespace {

// The DS rig with bonds on the quick preset (100 kPa, 3 mm of shear, seed 1). Bonds off gives
// exactly the unbonded run whatever the bond fields say; bonds at sigma_max = tau_max = 2e4 Pa,
// S_n = S_t = 5e6 N/m^3 (5e7 is refused by the time step on this preset) form after
// consolidation and raise the peak by far more than the seed scatter (quick preset, Table 6,
// 100 kPa, seeds 1 / 2: see shear_rig_test.cpp, |d tau_peak| < 6 kPa). Such soft bonds stretch
// sigma_max / S_n = 4 mm before they break, more than a particle radius: in 3 mm of shear almost
// none do (0 or 1, depending on the trajectory), so breaking is shown on stiff bonds below.
TEST(ShearRigBonds, BondsFormAndRaiseThePeak) {
  ShearSpec spec = shear_preset(Preset::quick);
  spec.shear_displacement_m = 0.003;
  const ShearResult plain = run_shear(spec, SoilParameters{}, 100e3, 1);
  ASSERT_TRUE(plain.ok) << plain.error;
  SoilParameters off = bonded(2e4, 5e6);
  off.bonds_enabled = 0.0;
  const ShearResult off_r = run_shear(spec, off, 100e3, 1);
  ASSERT_TRUE(off_r.ok) << off_r.error;
  EXPECT_EQ(off_r.peak_shear_Pa, plain.peak_shear_Pa);  // bitwise: the bond fields are not used
  EXPECT_EQ(off_r.steps, plain.steps);
  EXPECT_EQ(off_r.bonds_formed, 0u);
  EXPECT_FALSE(off_r.bonds_enabled);
  EXPECT_TRUE(off_r.intact_bonds.empty());

  const ShearResult b = run_shear(spec, bonded(2e4, 5e6), 100e3, 1);
  ASSERT_TRUE(b.ok) << b.error;
  EXPECT_TRUE(b.bonds_enabled);
  EXPECT_GT(b.bonds_formed, 2 * b.particles);  // ~2.4 bonds per sphere (coordination ~5)
  EXPECT_EQ(b.bonds_broken, b.bonds_broken_normal + b.bonds_broken_shear);
  EXPECT_LT(b.bonds_broken, b.bonds_formed / 100);
  EXPECT_NEAR(b.bond_disk_radius_m, 5e-3 * 2.0 / 1.5, 1e-12);
  ASSERT_EQ(b.intact_bonds.size(), b.curve.size());
  EXPECT_EQ(b.intact_bonds.back(), b.bonds_formed - b.bonds_broken);
  EXPECT_GT(b.peak_shear_Pa, plain.peak_shear_Pa + 20e3) << plain.peak_shear_Pa << " -> " << b.peak_shear_Pa;
  EXPECT_NEAR(b.specimen_height_m, plain.specimen_height_m, 1e-12);  // same consolidation: bonds form after it
}

// Stiff, thin bonds like the effect catalogue's (S = 4e8 N/m^3, R_b = 1 mm before scaling) at
// sigma_max = tau_max = 1e5 Pa stretch 0.25 mm before they break: the shear band breaks them in
// numbers, in both modes' sum, and the intact count only falls.
TEST(ShearRigBonds, StiffBondsBreakInTheShearBand) {
  ShearSpec spec = shear_preset(Preset::quick);
  spec.shear_displacement_m = 0.003;
  SoilParameters p = bonded(1e5, 4e8);
  p.bond_disk_radius_m = 1e-3;
  for (const std::uint64_t seed : {1u, 2u}) {
    const ShearResult b = run_shear(spec, p, 100e3, seed);
    ASSERT_TRUE(b.ok) << b.error;
    EXPECT_GT(b.bonds_formed, 2 * b.particles) << seed;
    EXPECT_GT(b.bonds_broken, b.bonds_formed / 50) << seed << ": " << b.bonds_broken << " of " << b.bonds_formed;
    EXPECT_LT(b.bonds_broken, b.bonds_formed) << seed;
    EXPECT_EQ(b.bonds_broken, b.bonds_broken_normal + b.bonds_broken_shear) << seed;
    ASSERT_EQ(b.intact_bonds.size(), b.curve.size());
    for (std::size_t i = 1; i < b.intact_bonds.size(); ++i) EXPECT_LE(b.intact_bonds[i], b.intact_bonds[i - 1]);
    EXPECT_EQ(b.intact_bonds.back(), b.bonds_formed - b.bonds_broken) << seed;
    RecordProperty("broken_seed_" + std::to_string(seed), std::to_string(b.bonds_broken) + " of " +
                                                              std::to_string(b.bonds_formed) + " (normal " +
                                                              std::to_string(b.bonds_broken_normal) + ")");
  }
}

// A bond set stiffer than the contact step allows is run with a shorter step, said in a warning
// (S = 5e7 N/m^3 with the 5 mm disk needs ~3x the quick preset's step; see the refusal above).
TEST(ShearRigBonds, StiffBondsShortenTheStepInsteadOfFailing) {
  ShearSpec spec = shear_preset(Preset::quick);
  spec.shear_displacement_m = 0.0005;
  const ShearResult r = run_shear(spec, bonded(2e4, 5e7), 100e3, 1);
  ASSERT_TRUE(r.ok) << r.error;
  const ShearResult plain = run_shear(spec, SoilParameters{}, 100e3, 1);
  ASSERT_TRUE(plain.ok) << plain.error;
  EXPECT_LT(r.time_step_s, 0.5 * plain.time_step_s);
  EXPECT_GT(r.time_step_s, 0.1 * plain.time_step_s);
  bool said = false;
  for (const auto& w : r.warnings) said |= w.find("for the bond stiffness") != std::string::npos;
  EXPECT_TRUE(said);
  EXPECT_GT(r.bonds_formed, 0u);
}

}  // namespace
}  // namespace soilcal::core
