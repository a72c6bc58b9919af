#pragma once
/// Types shared by the contact parts: the geometry of one contact, the normal result, and the
/// per-contact history that survives neighbour-list rebuilds and particle re-sorting.

#include "core/vec3.hpp"

namespace soilcal::core {

/// Geometry of one contact between body i and body j (j may be a wall).
struct ContactGeometry {
  double overlap_m = 0.0;           ///< delta = r_i + r_j - distance; < 0 is a gap (JKR)
  double effective_radius_m = 0.0;  ///< R* (Liu et al. 2023, Eq. 7)
};

/// Normal force of one contact. Positive force pushes the bodies apart.
struct NormalResult {
  bool in_contact = false;            ///< false: no force, history is to be reset
  double force_N = 0.0;               ///< elastic normal force (repulsion > 0, attraction < 0)
  double repulsive_N = 0.0;           ///< repulsive (Hertzian) part, >= 0: caps friction and rolling
  double contact_radius_m = 0.0;      ///< a: sets the stiffnesses S_n = 2 E* a, S_t = 8 G* a
  double secant_stiffness_N_m = 0.0;  ///< repulsive_N / delta-like secant (4/3 E* a), for EPSD
  double sqrt_contact_radius = 0.0;   ///< JKR state: s = sqrt(a), the next step's warm start
  bool touched = false;               ///< JKR hysteretic state: the neck has formed
};

/// What a contact remembers between steps.
/// Sign rule: vectors are stored as seen from one body, in a pair list the row's particle (for a
/// wall contact, the particle). Seen from the other body, `shear_m` and `roll_torque_Nm` change
/// sign; the scalars do not. `reversed()` gives that view.
struct ContactHistory {
  Vec3 shear_m{};                    ///< Mindlin tangential spring displacement of i relative to j
  Vec3 roll_torque_Nm{};             ///< EPSD rolling spring torque acting on i
  double sqrt_contact_radius = 0.0;  ///< JKR warm start s = sqrt(a) (0: none)
  bool touched = false;              ///< JKR hysteretic: contact formed and not yet broken
  bool active = false;               ///< the contact existed at the last force evaluation

  [[nodiscard]] ContactHistory reversed() const {
    ContactHistory h = *this;
    h.shear_m = -shear_m;
    h.roll_torque_Nm = -roll_torque_Nm;
    return h;
  }
};

}  // namespace soilcal::core
