#pragma once
/// The calibrated quantities of the paper (Liu et al. 2023, Table 1 factors A-I and Table 6) as
/// one value type, their allowed ranges, the Plackett-Burman levels, and the conversion to engine
/// materials and pair properties.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/material.hpp"

namespace soilcal::core {

/// Soil DEM parameters, named as in paper_tables.json. Defaults are the paper's Table 6.
/// Surface energies are the paper preset's (physical-particle) values; a coarse-particle preset
/// scales them itself (see RigPreset::surface_energy_scale).
struct SoilParameters {
  double density_kg_m3 = 2650.0;              ///< particle density rho
  double poisson_ratio = 0.4;                 ///< A: soil Poisson's ratio nu, [0, 0.5]
  double shear_modulus_Pa = 3e7;              ///< B: soil shear modulus G; E = 2 G (1 + nu)
  double soil_soil_restitution = 0.2;         ///< C
  double soil_soil_static_friction = 0.734;   ///< D
  double soil_soil_rolling_friction = 0.151;  ///< E
  double soil_steel_restitution = 0.2;        ///< F
  double soil_steel_static_friction = 0.6;    ///< G
  double soil_steel_rolling_friction = 0.2;   ///< H
  double jkr_surface_energy_J_m2 = 0.33;      ///< I: soil-soil JKR surface energy gamma (Liu et al. 2023, Eq. 1)
  /// Soil-steel JKR surface energy; not a factor of the paper (EDEM default: none), 0 = no adhesion.
  double soil_steel_surface_energy_J_m2 = 0.0;
  /// Contact model switch (a number so that it sits in the parameter table): 0 = Hertz-Mindlin
  /// with JKR only (the paper's AoR calibration, default); 1 = Hertz-Mindlin with Bonding on top
  /// of JKR (Liu et al. 2023, Sec. 3.5: the corrected DS model). Only 0 and 1 are allowed. The bond fields
  /// below are used only when it is 1 (core/rigs/bonding.hpp; the direct shear rig bonds).
  double bonds_enabled = 0.0;
  // Bonds (Liu et al. 2023, Eq. 11-13, Table 6 values), paper-preset (R = 1.5 mm) units; a coarse preset
  // scales R_b (bonding.hpp).
  double bond_normal_stiffness_N_m3 = 1e5;      ///< S_n per unit area
  double bond_shear_stiffness_N_m3 = 1e5;       ///< S_tau per unit area
  double bond_critical_normal_stress_Pa = 8e3;  ///< sigma_max
  double bond_critical_shear_stress_Pa = 8e3;   ///< tau_max
  double bond_disk_radius_m = 0.005;            ///< R_b
  double bond_contact_radius_factor = 1.1;      ///< bonding reach / particle radius

  /// True when `bonds_enabled` is 1.
  [[nodiscard]] bool bonds() const { return bonds_enabled == 1.0; }
  /// Throws std::invalid_argument naming the first field outside its allowed range; with bonds
  /// enabled also a bond stiffness, critical stress or disk radius that is not > 0.
  void validate() const;
};

/// One named parameter: its allowed range (closed unless noted) and, for the nine PB factors,
/// the paper's Table 1 levels.
struct ParameterInfo {
  std::string_view name;    ///< field name, as in paper_tables.json
  std::string_view factor;  ///< "A".."I" for the PB factors, "" otherwise
  double min = 0.0;         ///< allowed minimum
  double max = 0.0;         ///< allowed maximum
  bool min_open = false;    ///< the minimum itself is not allowed
  double pb_low = 0.0;      ///< PB -1 level (factors only)
  double pb_high = 0.0;     ///< PB +1 level (factors only)
  double SoilParameters::*field = nullptr;
  bool is_switch = false;  ///< only min and max themselves are allowed (bonds_enabled)
};

/// All parameters, in the order of SoilParameters.
const std::vector<ParameterInfo>& parameter_table();
/// The entry for `name` or for a factor letter ("D"); nullopt if unknown.
std::optional<ParameterInfo> find_parameter(std::string_view name_or_factor);
/// Sets one parameter by name (or factor letter). Throws std::invalid_argument for an unknown
/// name (listing the known ones) or a value outside the allowed range (naming both).
void set_parameter(SoilParameters& p, std::string_view name, double value);
/// Reads one parameter by name (or factor letter); throws std::invalid_argument if unknown.
double get_parameter(const SoilParameters& p, std::string_view name);
/// Table 6 with the nine PB factors A-I at the centre of their Table 1 ranges (coded 0): the
/// base point of one-factor PB effects.
SoilParameters pb_center();
/// The parameters with one PB factor set to its low (-1), centre (0) or high (+1) level.
SoilParameters at_pb_level(SoilParameters p, std::string_view name_or_factor, double coded);

/// 65Mn spring steel of the cylinder, plates and shear box: E 2.06e11 Pa, nu 0.3, 7850 kg/m^3.
Material steel_65mn();
/// The soil material: E = 2 G (1 + nu) from the shear modulus; nu is capped at 0.499 because
/// the engine needs nu < 0.5 (the paper's PB high level of A is 0.5).
Material soil_material(const SoilParameters& p);
/// Soil-soil pair properties; `surface_energy_scale` multiplies gamma (coarse-particle presets).
PairProperties soil_soil_properties(const SoilParameters& p, double surface_energy_scale = 1.0);
/// Soil-steel pair properties.
PairProperties soil_steel_properties(const SoilParameters& p, double surface_energy_scale = 1.0);

}  // namespace soilcal::core
