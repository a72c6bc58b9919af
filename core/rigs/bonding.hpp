#pragma once
/// The soil's bonds (Liu et al. 2023, Sec. 3.5, "Hertz-Mindlin with Bonding" on top of JKR): one function
/// the rigs call to glue the soil particles together, with the coarse-preset scaling.
///
/// Parameters: `SoilParameters::bonds_enabled` (0 or 1) and the bond fields (Liu et al. 2023, Table 6
/// names), given in paper-preset units (R = 1.5 mm, R_b = 5 mm).
///
/// Scaling for coarse presets (`length_scale` = R_preset / 1.5 mm, bond_length_scale()):
/// - geometric similarity: R_b -> R_b x length_scale, so the disk keeps its size relative to the
///   particle (the paper's R_b / R = 5 / 1.5 = 3.3) and the contact radius factor stays the same;
/// - stress similarity: sigma_max, tau_max and S_n, S_t (per unit area) are kept. A bond then
///   carries sigma_max pi R_b^2 ~ R^2, the same ratio to the contact forces of a specimen under a
///   normal stress sigma (~ sigma d^2) at any R; in the shear box its contribution to the cohesion
///   is c_bond ~ (bonds per area ~ 1/d^2) x sigma_max pi R_b^2 ~ sigma_max (R_b / R)^2, which does
///   not depend on R. What is not kept: the stretch at break sigma_max / S_n is the same length at
///   any R, i.e. a smaller fraction of a coarse particle (coarse bonds are relatively more
///   brittle), and the bond's stiffness relative to the Hertz contacts changes as R^2 / R.
///   Measured (docs/RESOLUTION.md, "Bonded soil against particle size"): bonds of 2.5e5 Pa add
///   ~22 kPa of strength at 2 mm, 30 at 1.5 mm and 37 at 1.05 mm, so the brittleness is not
///   negligible; S_n ~ 1 / R (a bond of constant modulus) would keep the stretch at break.
/// Where bonds form: in the direct shear specimen (compacted, consolidated: the hardened soil the
/// paper bonded), once consolidated. The AoR heap is loose poured soil, not cemented, so the AoR
/// rig forms none; bonds therefore leave the AoR calibration untouched, as in the paper, whose
/// bonded model keeps the AoR (44.2 deg against 44.32).
/// Nothing is clamped: a bond set the time step cannot carry is refused with the engine's
/// message (World::form_bonds: every bond mode needs 1/omega >= 5 dt). With R_b > R the twist
/// and bending modes (S_t J, S_n J/2 against the sphere's small moment of inertia) are the
/// stiffest, so the limit on S_n = S_t is ~20x tighter than the normal mode alone suggests.

#include <cstddef>
#include <optional>
#include <string>

#include "core/contact/bond.hpp"
#include "core/rigs/soil_parameters.hpp"
#include "core/world.hpp"

namespace soilcal::core {

/// R_preset / R_paper (1.5 mm): the factor applied to the bond disk radius.
double bond_length_scale(double mean_radius_m);

/// The engine's bond properties from the parameters: R_b scaled by `length_scale`, stresses and
/// stiffnesses per area as given. Does not check bonds_enabled.
BondProperties soil_bond_properties(const SoilParameters& p, double length_scale);

/// What form_soil_bonds did.
struct BondingReport {
  bool enabled = false;         ///< params.bonds_enabled == 1
  std::size_t formed = 0;       ///< bonds glued by this call
  BondProperties properties{};  ///< as applied (scaled R_b)
  double contact_radius_factor = 0.0;
  double length_scale = 1.0;
  std::string error;  ///< non-empty: refused, nothing formed
  [[nodiscard]] bool ok() const { return error.empty(); }
};

/// With bonds enabled, glues every pair of `soil` spheres closer than
/// bond_contact_radius_factor (r_i + r_j) (World::form_bonds, soil material only). Never throws:
/// a refusal (time step, invalid properties) comes back in `error`, prefixed with what was
/// applied. With bonds disabled does nothing (enabled = false, formed = 0).
BondingReport form_soil_bonds(World& world, const SoilParameters& params, MaterialId soil, double length_scale);

/// The same time-step check before simulating: forms a bond between two touching spheres of
/// radius `min_radius_m` in a scratch world with `time_step_s` (the smallest spheres are the
/// most critical pair). Returns the error form_soil_bonds would give, or nullopt if it passes
/// (or bonds are off). Throws std::invalid_argument for parameters that fail validate().
std::optional<std::string> check_soil_bonds(const SoilParameters& params, double length_scale, double min_radius_m,
                                            double time_step_s);

/// The rigs' step with bonds: they are part of the material, so a set the contact step
/// `time_step_s` cannot carry shortens the step (as an EDEM user would) rather than being
/// refused: up to 10 reductions by 0.8 (to 0.11 x), checked by check_soil_bonds. Sets
/// `time_step_s` to the step that fits; returns why none does (nullopt: fits, or bonds off).
std::optional<std::string> fit_time_step_to_bonds(const SoilParameters& params, double length_scale,
                                                  double min_radius_m, double& time_step_s);

}  // namespace soilcal::core
