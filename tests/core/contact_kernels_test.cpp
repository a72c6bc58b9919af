// The contact kernel's copies (contact_kernels.hpp): the AVX-512 one gives the portable one's
// bits on every model combination, and both give the scalar pipeline's contact law.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>

#include "core/contact/contact_kernels.hpp"
#include "core/material.hpp"

namespace soilcal::core {
namespace {

// Liu et al. 2023, Table 6 soil; a cohesive soil-soil pair with EPSD's damping
PairLaw soil_law(NormalModel n, RollingModel r) {
  const Material soil{"soil", 8.4e7, 0.4, 2650.0};
  PairProperties p;
  p.restitution = 0.38;
  p.sliding_friction = 0.52;
  p.rolling_friction = 0.18;
  p.surface_energy_J_m2 = 0.06;
  p.rolling_damping_ratio = 0.3;
  return make_pair_law(soil, soil, p, ContactModels{n, JkrVariant::edem, r}, 1.5e-3);
}

// A batch of `size` contacts as the pair loop meets them: spheres of 1.35-1.65 mm, overlaps from
// a JKR gap to ~1 % of the radius, a warm start near the root, none (new contacts) or far off,
// springs small (sticking) or large (sliding), and now and then a wall (j = the wall).
ContactBatch random_batch(std::mt19937_64& g, std::size_t size, const PairLaw& law, NormalModel n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ContactBatch b;
  b.size = size;
  for (std::size_t k = 0; k < size; ++k) {
    const bool wall = g() % 8 == 0;
    const double ri = 1.5e-3 * (1 + 0.1 * u(g)), rj = wall ? 0.0 : 1.5e-3 * (1 + 0.1 * u(g));
    const double rs = wall ? ri : ri * rj / (ri + rj);
    const double gap = n == NormalModel::jkr ? std::cbrt(law.jkr.critical_gap3 * rs) : 0.0;
    const double overlap = -0.9 * gap + 1e-9 + (1e-5 + 0.9 * gap) * 0.5 * (1 + u(g));
    const Vec3 dir{u(g), u(g), u(g) + 2.0};
    const double r = wall ? 1.0 : ri + rj - overlap;
    b.d.set(k, dir * (r / norm(dir)));
    b.distance_m[k] = r;
    b.overlap_m[k] = overlap;
    b.radius_i_m[k] = ri;
    b.radius_j_m[k] = rj;
    b.lever_i_m[k] = wall ? ri - overlap : ri - 0.5 * overlap;
    b.lever_j_m[k] = wall ? 0.0 : rj - 0.5 * overlap;
    b.effective_radius_m[k] = rs;
    b.effective_mass_kg[k] = 3.7e-5 * (1 + 0.2 * u(g));
    b.rolling_inertia_kg_m2[k] = 6e-11 * (1 + 0.2 * u(g));
    b.jkr_repulsion_factor[k] = jkr_repulsion_factor(law.jkr, rs);
    b.dv.set(k, Vec3{u(g), u(g), u(g)} * 0.3);
    b.lever.set(k, Vec3{u(g), u(g), u(g)} * 3e-4);
    b.omega_rel.set(k, Vec3{u(g), u(g), u(g)} * 20.0);
    const double spring = g() % 2 ? 1e-7 : 1e-5;
    b.shear.set(k, Vec3{u(g), u(g), u(g)} * spring);
    b.roll.set(k, Vec3{u(g), u(g), u(g)} * spring * 1e-2);
    const double root = std::sqrt(std::sqrt(std::max(overlap, 1e-8) * rs));
    const unsigned warm = g() % 4;
    b.sqrt_contact_radius[k] = warm == 0 ? 0.0 : root * (warm == 1 ? 3.0 : 1.0 + 0.01 * u(g));
  }
  return b;
}

// The batch's outputs and histories, word by word.
bool same_bits(const ContactBatch& a, const ContactBatch& b, std::size_t k, std::string& what) {
  const auto same = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  const std::pair<const char*, std::pair<Vec3, Vec3>> vectors[] = {{"force", {a.force.get(k), b.force.get(k)}},
                                                                   {"torque_i", {a.torque_i.get(k), b.torque_i.get(k)}},
                                                                   {"torque_j", {a.torque_j.get(k), b.torque_j.get(k)}},
                                                                   {"shear", {a.shear.get(k), b.shear.get(k)}},
                                                                   {"roll", {a.roll.get(k), b.roll.get(k)}}};
  for (const auto& [name, v] : vectors)
    if (!same(v.first.x, v.second.x) || !same(v.first.y, v.second.y) || !same(v.first.z, v.second.z)) {
      what = name;
      return false;
    }
  const std::pair<const char*, std::pair<double, double>> scalars[] = {
      {"sqrt_contact_radius", {a.sqrt_contact_radius[k], b.sqrt_contact_radius[k]}},
      {"rolling_i_Nm", {a.rolling_i_Nm[k], b.rolling_i_Nm[k]}},
      {"rolling_j_Nm", {a.rolling_j_Nm[k], b.rolling_j_Nm[k]}}};
  for (const auto& [name, v] : scalars)
    if (!same(v.first, v.second)) {
      what = name;
      return false;
    }
  return true;
}

struct Combination {
  NormalModel normal;
  RollingModel rolling;
};
constexpr Combination kCombinations[] = {
    {NormalModel::hertz, RollingModel::none},          {NormalModel::hertz, RollingModel::constant_torque},
    {NormalModel::hertz, RollingModel::epsd},          {NormalModel::jkr, RollingModel::none},
    {NormalModel::jkr, RollingModel::constant_torque}, {NormalModel::jkr, RollingModel::epsd}};

ContactOutput scalar_law(Combination c, const PairLaw& law, const ContactInput& in, ContactHistory& h) {
  ContactOutput out;
  const auto with_rolling = [&]<NormalModel N>() {
    switch (c.rolling) {
      case RollingModel::none: out = resolve_contact<N, RollingModel::none>(law, in, h); break;
      case RollingModel::constant_torque: out = resolve_contact<N, RollingModel::constant_torque>(law, in, h); break;
      case RollingModel::epsd: out = resolve_contact<N, RollingModel::epsd>(law, in, h); break;
    }
  };
  if (c.normal == NormalModel::hertz) with_rolling.template operator()<NormalModel::hertz>();
  else with_rolling.template operator()<NormalModel::jkr>();
  return out;
}

ContactKernelFunction kernel(ContactKernel k, Combination c) {
  return contact_kernel_table(k).resolve[static_cast<int>(c.normal)][static_cast<int>(c.rolling)];
}

TEST(ContactKernels, TheAvx512CopyGivesThePortableBitsOnEveryModelCombination) {
  if (!contact_kernel_available(ContactKernel::avx512))
    GTEST_SKIP() << "no AVX-512 kernel in this build or on this CPU: only the portable one runs here";
  std::mt19937_64 g(20261224);
  for (const Combination c : kCombinations) {
    const PairLaw law = soil_law(c.normal, c.rolling);
    std::size_t contacts = 0;
    for (int t = 0; t < 400; ++t) {
      const std::size_t size = 1 + g() % ContactBatch::kCapacity;  // every remainder of 4 and 8 lanes
      ContactBatch a = random_batch(g, size, law, c.normal), b = a;
      kernel(ContactKernel::portable, c)(law, 1.06e-5, a);
      kernel(ContactKernel::avx512, c)(law, 1.06e-5, b);
      for (std::size_t k = 0; k < size; ++k, ++contacts) {
        std::string what;
        ASSERT_TRUE(same_bits(a, b, k, what))
            << "normal " << static_cast<int>(c.normal) << " rolling " << static_cast<int>(c.rolling) << ", batch " << t
            << " contact " << k << ": " << what << " differs";
      }
    }
    EXPECT_GT(contacts, 10000u);
  }
}

// The kernel is the pipeline of contact_law.hpp: the same forces as resolve_contact one contact
// at a time, to rounding (the scalar path may contract multiply-adds, the kernel never does).
TEST(ContactKernels, EachKernelIsTheScalarContactLaw) {
  std::mt19937_64 g(7);
  for (const ContactKernel kind : {ContactKernel::portable, ContactKernel::avx512}) {
    if (!contact_kernel_available(kind)) continue;
    for (const Combination c : kCombinations) {
      const PairLaw law = soil_law(c.normal, c.rolling);
      ContactBatch b = random_batch(g, ContactBatch::kCapacity, law, c.normal);
      const ContactBatch in = b;
      kernel(kind, c)(law, 1.06e-5, b);
      for (std::size_t k = 0; k < in.size; ++k) {
        ContactInput ci;
        ci.normal = in.d.get(k) * (1.0 / in.distance_m[k]);
        ci.overlap_m = in.overlap_m[k];
        ci.effective_radius_m = in.effective_radius_m[k];
        ci.effective_mass_kg = in.effective_mass_kg[k];
        ci.velocity_m_s = in.dv.get(k) + cross(in.lever.get(k), ci.normal);
        ci.omega_rel_rad_s = in.omega_rel.get(k);
        ci.radius_i_m = in.radius_i_m[k];
        ci.radius_j_m = in.radius_j_m[k];
        ci.rolling_inertia_kg_m2 = in.rolling_inertia_kg_m2[k];
        ci.dt_s = 1.06e-5;
        ci.jkr_repulsion_factor = in.jkr_repulsion_factor[k];
        ContactHistory h;
        h.shear_m = in.shear.get(k);
        h.roll_torque_Nm = in.roll.get(k);
        h.sqrt_contact_radius = in.sqrt_contact_radius[k];
        const ContactOutput out = scalar_law(c, law, ci, h);
        ASSERT_TRUE(out.in_contact) << "contact " << k;
        const Vec3 f = b.force.get(k);
        EXPECT_LE(norm(f - out.force_N), 1e-9 * norm(out.force_N)) << "contact " << k;
        EXPECT_LE(norm(b.shear.get(k) - h.shear_m), 1e-9 * norm(h.shear_m) + 1e-24) << "contact " << k;
      }
    }
  }
}

TEST(ContactKernels, TheKernelIsChosenByNameAndRefusedWhereItCannotRun) {
  EXPECT_EQ(contact_kernel_from_name("portable"), ContactKernel::portable);
  EXPECT_EQ(contact_kernel_from_name("avx512"), ContactKernel::avx512);
  try {
    contact_kernel_from_name("sse2");
    FAIL() << "an unknown kernel name was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("portable, avx512"), std::string::npos) << e.what();
  }
  const ContactKernel before = active_contact_kernel();
  select_contact_kernel(ContactKernel::portable);
  EXPECT_EQ(active_contact_kernel(), ContactKernel::portable);
  if (contact_kernel_available(ContactKernel::avx512)) {
    select_contact_kernel(ContactKernel::avx512);
    EXPECT_EQ(active_contact_kernel(), ContactKernel::avx512);
  } else {
    EXPECT_THROW(select_contact_kernel(ContactKernel::avx512), std::invalid_argument);
  }
  select_contact_kernel(before);
}

}  // namespace
}  // namespace soilcal::core
