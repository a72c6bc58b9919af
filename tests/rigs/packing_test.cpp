// Rain packing and settling: non-overlapping, inside the region, on target, and seeded.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "core/rigs/aor_rig.hpp"
#include "core/rigs/packing.hpp"
#include "core/rigs/soil_parameters.hpp"

namespace soilcal::core {
namespace {

RainSpec cylinder_spec() {
  RainSpec s;
  s.region = CylinderRegion{0.0, 0.0, 0.03, 0.0};
  s.sizes = {{1.5e-3, 2e-3, 2.5e-3}, {1.0, 2.0, 1.0}, false};
  s.fill_height_m = 0.04;
  s.max_height_m = 0.5;
  return s;
}

TEST(RainPack, NonOverlappingInsideTheRegionAndOnTarget) {
  const RainSpec s = cylinder_spec();
  const RainPacking p = rain_pack(s, 5);
  const double vol = 4.0 / 3.0 * std::numbers::pi * s.sizes.mean_cubed_radius_m3();
  const double target = std::numbers::pi * 0.03 * 0.03 * 0.04 * s.solid_fraction_estimate / vol;
  EXPECT_NEAR(static_cast<double>(p.positions_m.size()), target, 1.0);
  EXPECT_GT(p.layers, 3u);
  for (std::size_t i = 0; i < p.positions_m.size(); ++i) {
    const Vec3& x = p.positions_m[i];
    EXPECT_LE(std::hypot(x.x, x.y) + p.radii_m[i], 0.03 + 1e-12);
    EXPECT_GE(x.z - p.radii_m[i], 0.0);
    for (std::size_t j = 0; j < i; ++j)
      ASSERT_GE(norm(x - p.positions_m[j]), p.radii_m[i] + p.radii_m[j]) << i << " " << j;
  }
  // all three sizes drawn in about the 1 : 2 : 1 number ratio
  int n_mid = 0;
  for (double r : p.radii_m) n_mid += r == 2e-3;
  EXPECT_NEAR(static_cast<double>(n_mid) / static_cast<double>(p.radii_m.size()), 0.5, 0.07);
}

TEST(RainPack, MassTargetAndBoxRegion) {
  RainSpec s;
  s.region = BoxRegion{{-0.02, -0.01, 0.0}, {0.02, 0.01, 0.1}};
  s.sizes = {{1e-3, 2e-3}, {0.5, 0.5}, true};  // by mass: 8x more small ones by number
  s.mass_kg = 0.01;
  s.density_kg_m3 = 2650.0;
  const RainPacking p = rain_pack(s, 1);
  EXPECT_GE(p.mass_kg, 0.01);
  EXPECT_LT(p.mass_kg, 0.01 + 2650.0 * 4.0 / 3.0 * std::numbers::pi * 8e-9);
  double small_mass = 0.0;
  for (std::size_t i = 0; i < p.radii_m.size(); ++i) {
    EXPECT_LE(std::abs(p.positions_m[i].x) + p.radii_m[i], 0.02 + 1e-12);
    EXPECT_LE(std::abs(p.positions_m[i].y) + p.radii_m[i], 0.01 + 1e-12);
    if (p.radii_m[i] == 1e-3) small_mass += 2650.0 * 4.0 / 3.0 * std::numbers::pi * 1e-9;
  }
  EXPECT_NEAR(small_mass / p.mass_kg, 0.5, 0.1);
}

TEST(RainPack, SameSeedSamePackingDifferentSeedsDiffer) {
  const RainSpec s = cylinder_spec();
  const RainPacking a = rain_pack(s, 42), b = rain_pack(s, 42), c = rain_pack(s, 43);
  ASSERT_EQ(a.positions_m.size(), b.positions_m.size());
  for (std::size_t i = 0; i < a.positions_m.size(); ++i) {
    EXPECT_EQ(a.positions_m[i], b.positions_m[i]);
    EXPECT_EQ(a.radii_m[i], b.radii_m[i]);
  }
  std::size_t same = 0;
  for (std::size_t i = 0; i < std::min(a.positions_m.size(), c.positions_m.size()); ++i)
    same += a.positions_m[i] == c.positions_m[i];
  EXPECT_EQ(same, 0u);
}

TEST(RainPack, BadSpecsNameTheField) {
  RainSpec s = cylinder_spec();
  s.layer_area_fraction = 0.9;
  try {
    rain_pack(s, 1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rain.layer_area_fraction = 0.9"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(0, 0.54]"), std::string::npos) << e.what();
  }
  s = cylinder_spec();
  s.sizes.weights = {1.0};
  EXPECT_THROW(rain_pack(s, 1), std::invalid_argument);
  s = cylinder_spec();
  s.max_height_m = 0.05;  // the column would not fit
  EXPECT_THROW(rain_pack(s, 1), std::invalid_argument);
}

// Settles a small cohesive packing in a steel cup twice with one seed, once with another.
std::vector<Vec3> settled(std::uint64_t seed, SettleOutcome& out) {
  RainSpec s = cylinder_spec();
  s.region = CylinderRegion{0.0, 0.0, 0.015, 0.0};
  s.fill_height_m = 0.02;
  const RainPacking p = rain_pack(s, seed);
  const SoilParameters params = pb_center();
  const RigContactSetup c = rig_contacts(params, 1.0, RollingChoice::epsd);
  WorldSettings ws;
  ws.models = c.models;
  ws.time_step_s = rig_time_step_s(soil_material(params), c.soil_soil, 1.5e-3, 0.25);
  World w(ws);
  const MaterialId soil = w.add_material(soil_material(params)), steel = w.add_material(steel_65mn());
  w.set_pair_properties(soil, soil, c.soil_soil);
  w.set_pair_properties(soil, steel, c.soil_steel);
  w.add_wall("floor", PlaneWall{{0, 0, 0}, {0, 0, 1}}, steel);
  w.add_wall("cup", CylinderWall{{0, 0, 0.1}, {0, 0, 1}, 0.015, 0.1}, steel);
  std::vector<ParticleId> ids;
  for (std::size_t i = 0; i < p.positions_m.size(); ++i) {
    SphereSpec sp;
    sp.position_m = p.positions_m[i];
    sp.radius_m = p.radii_m[i];
    sp.material = soil;
    ids.push_back(w.add_sphere(sp));
  }
  w.initialize();
  SettleCriterion crit;
  crit.ke_per_particle_J = 1e-9;  // ~5 mm/s for the mean particle
  crit.min_time_s = 0.1;
  crit.max_time_s = 0.6;
  out = settle(w, ids, crit, {}, "settling", 0.0, 1.0);
  std::vector<Vec3> x;
  for (ParticleId id : ids) x.push_back(w.position_m(id));
  return x;
}

TEST(Settle, ReachesTheThresholdAndIsBitwiseReproducible) {
  SettleOutcome o1, o2, o3;
  const std::vector<Vec3> a = settled(7, o1), b = settled(7, o2), c = settled(8, o3);
  EXPECT_TRUE(o1.settled);
  EXPECT_LT(o1.ke_per_particle_J, 1e-9);
  EXPECT_LT(o1.time_s, 0.6);
  EXPECT_GT(a.size(), 100u);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;  // bit for bit
  EXPECT_EQ(o1.time_s, o2.time_s);
  double mean_a = 0, mean_c = 0, moved = 0;
  for (const Vec3& x : a) mean_a += x.z / static_cast<double>(a.size());
  for (const Vec3& x : c) mean_c += x.z / static_cast<double>(c.size());
  for (std::size_t i = 0; i < std::min(a.size(), c.size()); ++i) moved += norm(a[i] - c[i]);
  EXPECT_GT(moved / static_cast<double>(a.size()), 1e-3);  // distinct packings ...
  EXPECT_NEAR(mean_a, mean_c, 0.1 * mean_a);               // ... of about the same height
}


// ---- shape mix (sphere / ellipsoid / cone clumps) ----

TEST(SoilShapes, UnitVolumeCentredAndDocumentedLayouts) {
  for (SoilShape sh : all_soil_shapes) {
    const SoilShapeInfo& i = soil_shape_info(sh);
    const MassProperties m = union_mass_properties(i.unit.spheres);
    std::printf("%-9s spheres %zu  volume/(4/3 pi) %.5f  bounding %.4f  smallest sphere %.4f  aspect %.3f  scale %.4f\n",
                std::string(soil_shape_name(sh)).c_str(), i.unit.spheres.size(), i.volume_m3 / (4.0 / 3.0 * std::numbers::pi),
                i.bounding_radius_m, i.min_sphere_radius_m, i.aspect_ratio, i.layout_scale);
    EXPECT_NEAR(i.volume_m3 / (4.0 / 3.0 * std::numbers::pi), 1.0, 1e-3);  // unit equivalent-volume radius
    if (sh != SoilShape::sphere) {
      EXPECT_EQ(m.volume_m3, i.volume_m3);  // what the engine will compute for it
    }
    EXPECT_LT(norm(m.center_m), 2e-3);     // centred on its centre of volume
    EXPECT_GE(i.bounding_radius_m, 1.0);
  }
  EXPECT_EQ(soil_shape_info(SoilShape::sphere).unit.spheres.size(), 1u);
  EXPECT_NEAR(soil_shape_info(SoilShape::ellipsoid).aspect_ratio, 1.5, 1e-9);
  EXPECT_NEAR(soil_shape_info(SoilShape::cone).aspect_ratio, 1.45, 1e-9);
  const auto& cone = soil_shape_info(SoilShape::cone).unit.spheres;
  ASSERT_EQ(cone.size(), 4u);
  for (std::size_t k = 1; k < cone.size(); ++k) {
    EXPECT_LT(cone[k].radius_m, cone[k - 1].radius_m);       // decreasing along the axis
    EXPECT_GT(cone[k].center_m.x, cone[k - 1].center_m.x);
    EXPECT_LT(norm(cone[k].center_m - cone[k - 1].center_m), cone[k].radius_m + cone[k - 1].radius_m);  // overlapping
  }
}

RainSpec mix_spec(const ShapeMix& mix) {
  RainSpec s = cylinder_spec();
  s.shapes = mix;
  s.fill_height_m = 0.06;
  return s;
}

// The packing's spheres in a world (not initialized): clump members where the engine puts them.
struct PlacedSpheres {
  std::vector<Vec3> x;
  std::vector<double> r;
  std::vector<std::size_t> body;
};
PlacedSpheres place(const RainPacking& p) {
  World w;
  const MaterialId soil = w.add_material(soil_material(pb_center()));
  std::array<TemplateId, 3> t{};
  for (SoilShape sh : all_soil_shapes) t[static_cast<std::size_t>(sh)] = w.add_clump_template(soil_shape_info(sh).unit);
  PlacedSpheres out;
  for (std::size_t i = 0; i < p.positions_m.size(); ++i) {
    if (p.shapes[i] == SoilShape::sphere) {
      out.x.push_back(p.positions_m[i]);
      out.r.push_back(p.radii_m[i]);
      out.body.push_back(i);
      continue;
    }
    const ClumpId c = w.add_clump({.shape = t[static_cast<std::size_t>(p.shapes[i])], .position_m = p.positions_m[i],
                                   .orientation = p.orientations[i], .material = soil, .scale = p.radii_m[i]});
    for (ParticleId id : w.clump_spheres(c)) {
      out.x.push_back(w.position_m(id));
      out.r.push_back(w.radius_m(id));
      out.body.push_back(i);
    }
  }
  return out;
}

TEST(RainPackShapes, NumberFractionsHonouredAndNoOverlaps) {
  const RainSpec s = mix_spec({0.5, 0.3, 0.2, false});
  const RainPacking p = rain_pack(s, 3);
  const std::size_t n = p.positions_m.size();
  ASSERT_GT(n, 300u);
  ASSERT_EQ(p.shapes.size(), n);
  ASSERT_EQ(p.orientations.size(), n);
  std::array<double, 3> count{};
  for (SoilShape sh : p.shapes) count[static_cast<std::size_t>(sh)] += 1.0;
  std::printf("number mix 0.5/0.3/0.2: %zu bodies, %.0f / %.0f / %.0f, %zu layers\n", n, count[0], count[1], count[2], p.layers);
  EXPECT_NEAR(count[0] / n, 0.5, 1.0 / n + 1e-12);  // the quota rule: within one body
  EXPECT_NEAR(count[1] / n, 0.3, 1.0 / n + 1e-12);
  EXPECT_NEAR(count[2] / n, 0.2, 1.0 / n + 1e-12);
  // same volume per drawn size: the count target of the sphere packing
  const double vol = 4.0 / 3.0 * std::numbers::pi * s.sizes.mean_cubed_radius_m3();
  EXPECT_NEAR(static_cast<double>(n), std::numbers::pi * 0.03 * 0.03 * 0.06 * s.solid_fraction_estimate / vol, 1.0);
  // every sphere of every body: inside the cylinder, above the floor, apart from other bodies
  const PlacedSpheres q = place(p);
  EXPECT_GT(q.x.size(), n + n / 3);
  double min_gap = 1e300;
  for (std::size_t i = 0; i < q.x.size(); ++i) {
    ASSERT_LE(std::hypot(q.x[i].x, q.x[i].y) + q.r[i], 0.03 + 1e-12) << i;
    ASSERT_GE(q.x[i].z - q.r[i], 0.0) << i;
    for (std::size_t j = 0; j < i; ++j)
      if (q.body[i] != q.body[j]) min_gap = std::min(min_gap, norm(q.x[i] - q.x[j]) - q.r[i] - q.r[j]);
  }
  EXPECT_GT(min_gap, 0.0);
  // clump orientations are random: long axes spread over the sphere of directions
  double mean_abs_z = 0.0;
  std::size_t clumps = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (p.shapes[i] != SoilShape::sphere) {
      mean_abs_z += std::abs(rotate(p.orientations[i], Vec3{1, 0, 0}).z);
      ++clumps;
    }
  EXPECT_NEAR(mean_abs_z / static_cast<double>(clumps), 0.5, 0.05);  // uniform directions: E|z| = 1/2
}

TEST(RainPackShapes, MassFractionsHonoured) {
  RainSpec s = mix_spec({0.2, 0.3, 0.5, true});
  s.sizes = {{1.2e-3, 2e-3, 2.8e-3}, {1.0, 1.0, 1.0}, true};
  s.max_height_m = 2.0;  // bounding spheres of cones are 1.57 equivalent radii: a taller column
  const RainPacking p = rain_pack(s, 11);
  std::array<double, 3> mass{};
  double total = 0.0, largest = 0.0;
  for (std::size_t i = 0; i < p.shapes.size(); ++i) {
    const double m = s.density_kg_m3 * soil_shape_info(p.shapes[i]).volume_m3 * std::pow(p.radii_m[i], 3);
    mass[static_cast<std::size_t>(p.shapes[i])] += m;
    total += m;
    largest = std::max(largest, m);
  }
  std::printf("mass mix 0.2/0.3/0.5: %zu bodies, mass fractions %.4f / %.4f / %.4f\n", p.shapes.size(), mass[0] / total,
              mass[1] / total, mass[2] / total);
  EXPECT_NEAR(p.mass_kg, total, 1e-6 * total);
  const double tol = 1.01 * largest / total;  // within one (largest) body
  EXPECT_NEAR(mass[0] / total, 0.2, tol);
  EXPECT_NEAR(mass[1] / total, 0.3, tol);
  EXPECT_NEAR(mass[2] / total, 0.5, tol);
}

TEST(RainPackShapes, SameSeedSamePackingDifferentSeedDiffers) {
  const RainSpec s = mix_spec(ShapeMix::equal_thirds());
  const RainPacking a = rain_pack(s, 21), b = rain_pack(s, 21), c = rain_pack(s, 22);
  ASSERT_EQ(a.positions_m.size(), b.positions_m.size());
  for (std::size_t i = 0; i < a.positions_m.size(); ++i) {
    ASSERT_EQ(a.positions_m[i], b.positions_m[i]) << i;
    ASSERT_EQ(a.radii_m[i], b.radii_m[i]) << i;
    ASSERT_EQ(a.shapes[i], b.shapes[i]) << i;
    ASSERT_EQ(a.orientations[i].w, b.orientations[i].w) << i;
    ASSERT_EQ(a.orientations[i].x, b.orientations[i].x) << i;
  }
  std::size_t same_x = 0, same_q = 0;
  for (std::size_t i = 0; i < std::min(a.positions_m.size(), c.positions_m.size()); ++i) {
    same_x += a.positions_m[i] == c.positions_m[i];
    same_q += a.shapes[i] != SoilShape::sphere && a.orientations[i].w == c.orientations[i].w;
  }
  EXPECT_EQ(same_x, 0u);
  EXPECT_EQ(same_q, 0u);
}

TEST(RainPackShapes, SpheresOnlyMixIsThePlainSpherePacking) {
  RainSpec s = cylinder_spec();
  const RainPacking a = rain_pack(s, 9);
  s.shapes = {1.0, 0.0, 0.0, true};
  const RainPacking b = rain_pack(s, 9);
  ASSERT_EQ(a.positions_m.size(), b.positions_m.size());
  for (std::size_t i = 0; i < a.positions_m.size(); ++i) {
    ASSERT_EQ(a.positions_m[i], b.positions_m[i]);
    ASSERT_EQ(b.shapes[i], SoilShape::sphere);
    ASSERT_EQ(b.bounding_radii_m[i], b.radii_m[i]);
  }
}

TEST(RainPackShapes, BadFractionsNameTheFieldAndRange) {
  auto message = [](const ShapeMix& mix) {
    try {
      rain_pack(mix_spec(mix), 1);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string neg = message({1.1, -0.1, 0.0, false});
  EXPECT_NE(neg.find("rain.shapes.sphere = 1.1"), std::string::npos) << neg;
  EXPECT_NE(neg.find("[0, 1]"), std::string::npos) << neg;
  EXPECT_NE(message({0.9, -0.1, 0.2, false}).find("rain.shapes.ellipsoid = -0.1"), std::string::npos);
  const std::string sum = message({0.5, 0.3, 0.1, false});
  EXPECT_NE(sum.find("rain.shapes fractions sum to 0.9"), std::string::npos) << sum;
  EXPECT_NE(sum.find("must be 1 within 1e-6"), std::string::npos) << sum;
  EXPECT_NE(message({0.5, 0.5, std::nan(""), false}).find("rain.shapes.cone = nan"), std::string::npos);
}

TEST(SettleBodies, ClumpsCountOnceWithTheirOwnMass) {
  // a packing of clumps falling in a cup: energy per body, settles, reproducible
  RainSpec s = mix_spec(ShapeMix::equal_thirds());
  s.region = CylinderRegion{0.0, 0.0, 0.015, 0.0};
  s.fill_height_m = 0.02;
  const RainPacking p = rain_pack(s, 4);
  const SoilParameters params = pb_center();
  const RigContactSetup c = rig_contacts(params, 1.0, RollingChoice::epsd);
  WorldSettings ws;
  ws.models = c.models;
  ws.time_step_s = rig_time_step_s(soil_material(params), c.soil_soil, smallest_sphere_radius_m(s.sizes, s.shapes), 0.25);
  World w(ws);
  const MaterialId soil = w.add_material(soil_material(params)), steel = w.add_material(steel_65mn());
  w.set_pair_properties(soil, soil, c.soil_soil);
  w.set_pair_properties(soil, steel, c.soil_steel);
  w.add_wall("floor", PlaneWall{{0, 0, 0}, {0, 0, 1}}, steel);
  w.add_wall("cup", CylinderWall{{0, 0, 0.1}, {0, 0, 1}, 0.015, 0.1}, steel);
  std::array<TemplateId, 3> t{};
  for (SoilShape sh : {SoilShape::ellipsoid, SoilShape::cone}) t[static_cast<std::size_t>(sh)] = w.add_clump_template(soil_shape_info(sh).unit);
  BodySet bodies;
  for (std::size_t i = 0; i < p.positions_m.size(); ++i) {
    if (p.shapes[i] == SoilShape::sphere) {
      bodies.spheres.push_back(w.add_sphere({.position_m = p.positions_m[i], .radius_m = p.radii_m[i], .material = soil}));
    } else {
      bodies.clumps.push_back(w.add_clump({.shape = t[static_cast<std::size_t>(p.shapes[i])], .position_m = p.positions_m[i],
                                           .orientation = p.orientations[i], .material = soil, .scale = p.radii_m[i],
                                           .velocity_m_s = {0, 0, -0.1}}));
    }
  }
  w.initialize();
  // at rest but the clumps: their kinetic energy counted once per clump, with the clump's mass
  double expected = 0.0;
  for (ClumpId k : bodies.clumps) expected += 0.5 * w.clump_mass_kg(k) * 0.01;
  EXPECT_NEAR(kinetic_energy_per_particle_J(w, bodies), expected / static_cast<double>(bodies.size()), 1e-12 * expected);
  SettleCriterion crit;
  crit.ke_per_particle_J = 1e-9;
  crit.min_time_s = 0.1;
  crit.max_time_s = 0.8;
  const SettleOutcome o = settle(w, bodies, crit, {}, "settling", 0.0, 1.0);
  std::printf("clump cup: %zu bodies (%zu clumps), settled %d after %.3f s, KE/body %.3e J\n", bodies.size(),
              bodies.clumps.size(), o.settled, o.time_s, o.ke_per_particle_J);
  EXPECT_TRUE(o.settled);
  EXPECT_FALSE(o.failed);
}

}  // namespace
}  // namespace soilcal::core
