// World: construction and initialize(), which validates the built scene and freezes it.
#include "core/world.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/range_error.hpp"
#include "core/time_step.hpp"
#include "core/world_detail.hpp"

namespace soilcal::core {

using detail::fail;
using detail::kInf;

World::World(WorldSettings settings) : settings_(std::move(settings)) {}

void World::initialize() {
  if (initialized_) fail("initialize: already initialized");
  const std::size_t nm = materials_.size();
  if (nm == 0) fail("initialize: no materials");
  for (const Material& m : materials_) validate(m);
  for (const Wall& w : walls_) validate_servo(w);
  validate_settings();

  // which materials are in use, and their smallest particles
  std::vector<char> used_mat(nm, 0);
  double r_min = 1e300, r_max = 0.0;
  std::vector<double> r_min_of(nm, 1e300);
  for (std::size_t i = 0; i < p_.size(); ++i) {
    used_mat[p_.material[i]] = 1;
    r_min = std::min(r_min, p_.radius_m[i]);
    r_max = std::max(r_max, p_.radius_m[i]);
    r_min_of[p_.material[i]] = std::min(r_min_of[p_.material[i]], p_.radius_m[i]);
  }

  skin_ = settings_.skin_m.value_or(p_.size() ? 0.2 * r_min : 1e-3);
  if (!(skin_ > 0.0)) throw_out_of_range("settings.skin_m", skin_, {'(', 0, kInf, ')'});
  make_pair_laws(used_mat, r_max);
  choose_time_step(used_mat, r_min_of);

  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (!std::isfinite(norm_squared(p_.position_m[i])) || !std::isfinite(norm_squared(p_.velocity_m_s[i])))
      fail("sphere " + std::to_string(p_.id[i]) + ": position_m and velocity_m_s must be finite");
    p_.force_N[i] = settings_.gravity_m_s2 * p_.gravity_mass_kg[i];
    p_.torque_Nm[i] = {};
    p_.rolling_magnitude_Nm[i] = 0.0;
  }
  initialized_ = true;
  rebuild_neighbors();
  compute_forces();
}

void World::validate_settings() const {
  constexpr int max_threads = 256;
  if (settings_.threads < 1 || settings_.threads > max_threads)
    throw_out_of_range("settings.threads", settings_.threads, {'[', 1, double(max_threads), ']'});
  if (!(settings_.time_step_fraction > 0.0 && settings_.time_step_fraction <= 1.0))
    throw_out_of_range("settings.time_step_fraction", settings_.time_step_fraction, {'(', 0, 1, ']'});
  if (!(settings_.max_overlap_fraction > 0.0 && settings_.max_overlap_fraction <= 1.0))
    throw_out_of_range("settings.max_overlap_fraction", settings_.max_overlap_fraction, {'(', 0, 1, ']'});
}

// The contact law and reach of each material pair in use: particle-particle and particle-wall.
void World::make_pair_laws(const std::vector<char>& used_mat, double r_max) {
  const std::size_t nm = materials_.size();
  std::vector<char> used_pair(nm * nm, 0);
  for (std::size_t a = 0; a < nm; ++a)
    for (std::size_t b = 0; b < nm; ++b)
      if (used_mat[a] && used_mat[b]) used_pair[a * nm + b] = 1;
  for (const Wall& w : walls_)
    for (std::size_t a = 0; a < nm; ++a)
      if (used_mat[a]) used_pair[a * nm + w.material] = used_pair[w.material * nm + a] = 1;
  for (const MeshWall& w : meshes_)
    for (std::size_t a = 0; a < nm; ++a)
      if (used_mat[a]) used_pair[a * nm + w.material] = used_pair[w.material * nm + a] = 1;
  laws_.assign(nm * nm, PairLaw{});
  reach_.assign(nm * nm, skin_);
  for (std::size_t a = 0; a < nm; ++a) {
    for (std::size_t b = 0; b < nm; ++b) {
      if (!used_pair[a * nm + b]) continue;
      const std::string pair_name = materials_[a].name + "-" + materials_[b].name;
      if (!pair_props_[a * nm + b])
        fail("pair '" + pair_name + "' is in use but has no pair properties (set_pair_properties)");
      validate(*pair_props_[a * nm + b], pair_name);
      // R* bound: a wall contact has R* = r_i, a pair at most r_max / 2; r_max bounds both
      laws_[a * nm + b] =
          make_pair_law(materials_[a], materials_[b], *pair_props_[a * nm + b], settings_.models, r_max);
      reach_[a * nm + b] = laws_[a * nm + b].max_gap_m + skin_;
    }
  }
}

// Liu et al. 2023, Eq. 14 per material with its smallest particle; the step is a fraction of it.
void World::choose_time_step(const std::vector<char>& used_mat, const std::vector<double>& r_min_of) {
  const std::size_t nm = materials_.size();
  rayleigh_dt_ = 1e300;
  for (std::size_t a = 0; a < nm; ++a) {
    if (!used_mat[a]) continue;
    const Material& m = materials_[a];
    rayleigh_dt_ = std::min(
        rayleigh_dt_, core::rayleigh_time_step_s(r_min_of[a], m.density_kg_m3, shear_modulus_Pa(m), m.poisson_ratio));
  }
  if (settings_.time_step_s) {
    dt_ = *settings_.time_step_s;
    if (!(dt_ > 0.0)) throw_out_of_range("settings.time_step_s", dt_, {'(', 0, kInf, ')'});
    if (dt_ > rayleigh_dt_)
      fail("settings.time_step_s = " + format_number(dt_) + " s exceeds the stable limit, the Rayleigh time step " +
           format_number(rayleigh_dt_) + " s (Liu et al. 2023, Eq. 14)");
  } else {
    dt_ = settings_.time_step_fraction * (p_.size() ? rayleigh_dt_ : 1e-5);
  }
  if (p_.size() == 0) rayleigh_dt_ = 0.0;
}

}  // namespace soilcal::core
