// The AoR rig against LAMMPS on the same particles (issue 15): our rig fills the tube and runs
// its whole protocol; the settled fill (sphere centres and radii at the end of `filling`) goes to
// LAMMPS (Debian's `lmp`, pair_style granular) as a data file with an input of the nearest
// contact model and the same protocol: the tube lifted at the rig's speed for the rig's lift
// time, then settling to the rig's kinetic-energy criterion. Both final heaps are measured by the
// same estimators (core/rigs/heap_measure.hpp). One JSON line on stdout.
//   soilcal_bench_aor_lammps [--preset quick|standard|paper] [--seed S] [--dir DIR] [--lmp PATH]
//
// What maps and what does not (docs/PERFORMANCE.md, "The AoR against LAMMPS"):
//   JKR: LAMMPS' is hysteretic (the neck forms on touch, breaks at delta_b), ours EDEM's
//     (Eqs. 1-2 act up to delta_c whether touched or not); same gamma (tests/core/lammps_jkr_test).
//   damping: `tsuji` with the same restitution (ours: Liu et al. 2023, Eqs. 4-5, EDEM's).
//   tangential: `mindlin NULL` (k_t = 8 G* a), x_gamma_t = sqrt(S_t / S_n) = sqrt(4 G* / E*).
//   rolling: `sds` against our EPSD: k_roll = 2.25 mu_r^2 k_n at the JKR zero-load contact radius
//     (EPSD's k_r = k_roll R*^2 with k_n = 4/3 E* a0), the same mobilisation limit mu_r R* F_n,
//     gamma_roll from eta_r 2 sqrt(I_r k_r); EPSD's k_r follows each contact's a, sds's does not.
//   tube: a smooth region cylinder of the facets' inner radius (ours: a ring of flat facets).
//   walls: LAMMPS mixes a wall as the particle's own material, so the wall's E and G are chosen
//     to give our soil-steel E* and G*.
#include <sys/resource.h>
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "core/contact/jkr_normal.hpp"
#include "core/rigs/aor_rig.hpp"
#include "core/rigs/heap_measure.hpp"
#include "core/rigs/presets.hpp"

using namespace soilcal::core;

namespace {

double process_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double children_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// atom_style sphere: id type diameter density x y z
void write_data(const std::string& path, const World& w, const AorSpec& spec, double density_kg_m3) {
  std::ofstream out(path);
  out.precision(17);
  out << "AoR fill from soilcal\n\n" << w.particle_count() << " atoms\n1 atom types\n\n";
  const double half_m = 2.0 * spec.cylinder_height_m;  // the heap spreads beyond the tube: our plate is infinite
  out << -half_m << ' ' << half_m << " xlo xhi\n" << -half_m << ' ' << half_m << " ylo yhi\n";
  out << -0.01 << ' ' << 2 * spec.cylinder_height_m << " zlo zhi\n\nAtoms # sphere\n\n";
  for (ParticleId i = 0; i < w.particle_count(); ++i) {
    const Vec3 x = w.position_m(i);
    out << i + 1 << " 1 " << 2 * w.radius_m(i) << ' ' << density_kg_m3 << ' ' << x.x << ' ' << x.y << ' ' << x.z
        << '\n';
  }
}

// The granular model arguments of one material pair (see the header for the mapping): R*, m*
// and I_r of a typical contact (two mean spheres, or a sphere on the wall).
std::string granular_model(double e_star_Pa, double g_star_Pa, const PairProperties& p, double r_star_m,
                           double rolling_inertia_kg_m2) {
  // LAMMPS mixes one material with itself: E* = E / (2 (1 - nu^2)), G* = E / (4 (1 + nu)(2 - nu)),
  // so G*/E* = q = (1 - nu) / (2 (2 - nu)) fixes nu, then E
  const double q = g_star_Pa / e_star_Pa;
  const double nu = (4.0 * q - 1.0) / (2.0 * q - 1.0);
  const double e_Pa = 2.0 * (1.0 - nu * nu) * e_star_Pa;
  // k_n at the adhesive contact's own size; a contact without adhesion (the steel) at a = R*/1000,
  // the order of a Hertz contact under a few grains' weight
  const double a0 = jkr_zero_load_contact_radius_m(p.surface_energy_J_m2, r_star_m, e_star_Pa);
  const double k_n = 4.0 / 3.0 * e_star_Pa * std::max(a0, 1e-3 * r_star_m);
  const double mu_r = p.rolling_friction;
  const double k_roll = 2.25 * mu_r * mu_r * k_n;  // EPSD's k_r = k_roll R*^2
  // eta_r 2 sqrt(I_r k_r) = gamma_roll R*^2
  const double gamma_roll = p.rolling_damping_ratio * 2.0 * std::sqrt(rolling_inertia_kg_m2 * k_roll) / r_star_m;
  std::ostringstream s;
  s.precision(10);
  s << "jkr " << e_Pa << ' ' << p.restitution << ' ' << nu << ' ' << p.surface_energy_J_m2
    << " damping tsuji tangential mindlin NULL " << std::sqrt(4.0 * q) << ' ' << p.sliding_friction << " rolling sds "
    << k_roll << ' ' << gamma_roll << ' ' << mu_r;
  return s.str();
}

struct Protocol {
  double dt_s, lift_s, lift_speed_m_s, rc_m, tube_height_m, skin_m;
  SettleCriterion settle;
  std::string pair, wall;
};

void write_input(const std::string& path, const Protocol& p) {
  std::ofstream in(path);
  in.precision(12);
  const auto lift_steps = static_cast<long>(std::llround(p.lift_s / p.dt_s));
  const auto check = std::max<long>(1, static_cast<long>(std::llround(p.settle.check_interval_s / p.dt_s)));
  const auto min_steps = static_cast<long>(std::llround(p.settle.min_time_s / p.dt_s));
  const auto max_steps = static_cast<long>(std::llround(p.settle.max_time_s / p.dt_s));
  in << "units si\natom_style sphere\natom_modify map array\nboundary f f f\nnewton off\ncomm_modify vel yes\n"
     << "read_data fill.data\n"
     << "neighbor " << p.skin_m << " bin\nneigh_modify delay 0\n"
     << "pair_style granular\npair_coeff * * " << p.pair << "\n"
     << "timestep " << p.dt_s << "\nfix grav all gravity 9.81 vector 0 0 -1\nfix integr all nve/sphere\n"
     << "fix plate all wall/gran granular " << p.wall << " zplane 0.0 NULL\n"
     << "variable lift equal " << p.lift_speed_m_s << "*elapsed*dt\n"
     << "region tube cylinder z 0 0 " << p.rc_m << " 0 " << p.tube_height_m
     << " side in open 1 open 2 move NULL NULL v_lift units box\n"
     << "fix tube all wall/gran/region granular " << p.wall << " region tube\n"
     << "thermo 1000\nrun " << lift_steps << "\nunfix tube\n"
     << "variable ke_pp equal ke/atoms\n"
     << "run " << min_steps << "\n"
     << "fix stop all halt " << check << " v_ke_pp < " << p.settle.ke_per_particle_J << " error continue\n"
     << "run " << std::max<long>(0, max_steps - min_steps) << "\n"
     << "write_dump all custom final.dump id x y z radius modify sort id\n";
}

bool read_dump(const std::string& path, std::vector<Vec3>& x, std::vector<double>& r) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line) && line.rfind("ITEM: ATOMS", 0) != 0) {
  }
  long id = 0;
  Vec3 p;
  double radius = 0;
  while (in >> id >> p.x >> p.y >> p.z >> radius) {
    x.push_back(p);
    r.push_back(radius);
  }
  return !x.empty();
}

// The steps LAMMPS ran, summed over its "Loop time of T on P procs for N steps" lines.
long lammps_steps(const std::string& log_path) {
  std::ifstream in(log_path);
  std::string line;
  long steps = 0;
  while (std::getline(in, line)) {
    const auto at = line.find(" procs for ");
    if (line.rfind("Loop time of", 0) == 0 && at != std::string::npos) steps += std::stol(line.substr(at + 11));
  }
  return steps;
}

std::string angles_json(const HeapMeasurement& m) {
  std::ostringstream s;
  s << '{';
  bool first = true;
  for (const HeapEstimate& e : heap_estimates(m)) {
    s << (first ? "" : ", ") << '"' << heap_estimator_name(e.estimator) << "\": ";
    if (e.deg) s << *e.deg;
    else s << "null";
    first = false;
  }
  return s.str() + "}";
}

}  // namespace

int main(int argc, char** argv) {
  std::string preset = "quick", dir = "aor_lammps", lmp = "lmp";
  std::uint64_t seed = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--preset") preset = v;
    else if (a == "--seed") seed = std::stoull(v);
    else if (a == "--dir") dir = v;
    else if (a == "--lmp") lmp = v;
    else {
      std::cerr << "unknown option " << a << '\n';
      return 2;
    }
  }
  std::filesystem::create_directories(dir);
  const AorSpec spec = aor_preset(preset_from_name(preset));
  const SoilParameters params;  // Table 6
  const Material soil = soil_material(params), steel = steel_65mn();
  const RigContactSetup contacts = [&] {
    RigContactSetup c = rig_contacts(params, spec.surface_energy_scale, spec.rolling);
    c.soil_soil.rolling_damping_ratio = c.soil_steel.rolling_damping_ratio = spec.rolling_damping_ratio;
    return c;
  }();

  double cpu_at_fill = 0.0;
  std::uint64_t steps_at_fill = 0;
  RunControl control;
  control.snapshot = [&](std::string_view phase, const World& w) {
    if (phase != "filling") return;
    cpu_at_fill = process_cpu_s();
    steps_at_fill = w.steps();
    write_data(dir + "/fill.data", w, spec, soil.density_kg_m3);
  };
  const AorResult ours = run_aor(spec, params, seed, control);
  const double ours_cpu_s = process_cpu_s() - cpu_at_fill;
  if (!ours.ok) {
    std::cerr << "soilcal run failed: " << ours.error << '\n';
    return 1;
  }

  const double r = std::cbrt(spec.sizes.mean_cubed_radius_m3());  // the mass-mean sphere
  const double m = soil.density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * r * r * r, i_plus = 1.4 * m * r * r;
  Protocol p{ours.time_step_s,
             ours.lift_time_s,
             spec.lift_speed_m_s,
             0.5 * spec.cylinder_diameter_m,
             spec.cylinder_height_m,
             0.2 * spec.sizes.min_radius_m(),  // the engine's skin
             spec.final_settle,
             granular_model(effective_youngs_modulus_Pa(soil, soil), effective_shear_modulus_Pa(soil, soil),
                            contacts.soil_soil, 0.5 * r, 0.5 * i_plus),
             granular_model(effective_youngs_modulus_Pa(soil, steel), effective_shear_modulus_Pa(soil, steel),
                            contacts.soil_steel, r, i_plus)};
  write_input(dir + "/aor.in", p);

  const double child0 = children_cpu_s();
  const auto t0 = std::chrono::steady_clock::now();
  const std::string cmd = "cd '" + dir + "' && '" + lmp + "' -in aor.in -log lammps.log > lammps.out 2>&1";
  const int rc = std::system(cmd.c_str());
  const double lammps_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double lammps_cpu_s = children_cpu_s() - child0;
  std::vector<Vec3> x;
  std::vector<double> radii;
  if (rc != 0 || !read_dump(dir + "/final.dump", x, radii)) {
    std::cerr << "LAMMPS failed (exit " << rc << "), see " << dir << "/lammps.out\n";
    return 1;
  }
  const HeapMeasurement theirs = measure_heap(x, radii, spec.measure);
  const std::uint64_t steps = ours.steps - steps_at_fill;
  const long their_steps = lammps_steps(dir + "/lammps.log");
  const double per_step_ratio =
      (ours_cpu_s / static_cast<double>(steps)) / (lammps_cpu_s / static_cast<double>(their_steps));
  std::cout.precision(6);
  std::cout << "{\"preset\": \"" << preset << "\", \"seed\": " << seed << ", \"particles\": " << ours.sphere_count
            << ", \"soilcal_steps\": " << steps << ", \"lammps_steps\": " << their_steps
            << ", \"soilcal_cpu_s\": " << ours_cpu_s << ", \"lammps_cpu_s\": " << lammps_cpu_s
            << ", \"lammps_wall_s\": " << lammps_wall_s << ", \"soilcal_over_lammps\": " << ours_cpu_s / lammps_cpu_s
            << ", \"soilcal_over_lammps_per_step\": " << per_step_ratio
            << ", \"soilcal_deg\": " << angles_json(ours.measurement) << ", \"lammps_deg\": " << angles_json(theirs)
            << ", \"lammps_pair\": \"" << p.pair << "\", \"lammps_wall\": \"" << p.wall << "\"}\n";
  return 0;
}
