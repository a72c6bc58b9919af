#pragma once
/// The DEM world: materials, spheres, walls, contact laws, gravity, and the time loop.
///
/// Lifecycle (build, freeze, run): add materials and their pair properties, then particles and
/// walls, then `initialize()` (validates everything, throws std::invalid_argument naming the
/// field and its allowed range), then `step()` / `advance(t)`. The loop itself never throws: a
/// diverging run (NaN, speed or overlap beyond a bound) stops and `error()` says which particle
/// and when.

#include <algorithm>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/bond_list.hpp"
#include "core/contact/bond.hpp"
#include "core/contact/contact_law.hpp"
#include "core/material.hpp"
#include "core/neighbors/cell_grid.hpp"
#include "core/neighbors/pair_list.hpp"
#include "core/particles.hpp"
#include "core/quaternion.hpp"
#include "core/shape.hpp"
#include "core/thread_team.hpp"
#include "core/vec3.hpp"
#include "core/walls/triangle_mesh.hpp"
#include "core/walls/wall.hpp"

namespace soilcal::core {

struct ContactBatch;  // core/contact/contact_batch.hpp

using MaterialId = std::uint32_t;
using ParticleId = std::uint32_t;
using WallId = std::uint32_t;
using TemplateId = std::uint32_t;
using ClumpId = std::uint32_t;
using MeshId = std::uint32_t;

/// How the pair loop finds the listed pairs in reach (World::pair_rows): the same pairs in the same
/// order either way, so the same bits. `automatic` scans when the particles' data (~140 bytes
/// each) outgrow the core's L2 cache, where the branch per neighbour stalls on cache misses.
enum class PairLoop { automatic, fused, scan };
/// Uses `loop` from the next neighbour rebuild on in every world of the process (benchmarks and
/// tests, as select_contact_kernel).
void select_pair_loop(PairLoop loop);
PairLoop selected_pair_loop();
/// "automatic", "fused" or "scan"; throws std::invalid_argument naming the allowed values.
PairLoop pair_loop_from_name(std::string_view name);

/// Scene-wide settings, fixed at `initialize()`.
struct WorldSettings {
  Vec3 gravity_m_s2{0.0, 0.0, -9.81};
  ContactModels models;               ///< normal / JKR variant / rolling model, all pairs
  double time_step_fraction = 0.2;    ///< of the Rayleigh step (Liu et al. 2023, Eq. 14), in (0, 1]
  std::optional<double> time_step_s;  ///< explicit step; refused above the Rayleigh step
  std::optional<double> skin_m;       ///< Verlet skin; default 0.2 x smallest radius
  double max_speed_m_s = 100.0;       ///< divergence bound on any particle speed
  double max_overlap_fraction = 0.5;  ///< divergence bound on overlap / smaller radius
  int threads = 1;                    ///< threads of the pair loop and particle pass (thread_team.hpp)
};

/// One sphere to add. A `fixed` sphere keeps its prescribed velocity (infinite mass).
struct SphereSpec {
  Vec3 position_m{};
  double radius_m = 0.0;
  MaterialId material = 0;
  Vec3 velocity_m_s{};
  Vec3 angular_velocity_rad_s{};
  bool fixed = false;
};

/// Force control of a plane or rectangle wall (a servo plate): each step the wall moves along its
/// normal (towards the particles) at  v = clamp(gain (target - measured), -max, max),  measured
/// being the normal force the particles exert on it; while it touches nothing it approaches at
/// max speed. The one servo of the engine (the direct shear rig's plate uses it).
struct ServoControl {
  double target_force_N = 0.0;  ///< >= 0 (target stress times the plate area)
  double gain_m_s_per_N = 0.0;  ///< > 0, (m/s) per N; stable for gain * contact stiffness * dt well below 1
  double max_speed_m_s = 0.0;   ///< > 0
};

/// Prescribed motion of a mesh wall: a constant velocity and a constant spin about an axis
/// through its reference point (which moves with it).
struct MeshMotion {
  Vec3 velocity_m_s{};
  Vec3 angular_velocity_rad_s{};
};

/// One rigid multisphere body to add, from a template registered with add_clump_template.
struct ClumpSpec {
  TemplateId shape = 0;
  Vec3 position_m{};         ///< where the centre of mass goes
  Quaternion orientation{};  ///< template frame -> world
  MaterialId material = 0;
  double scale = 1.0;  ///< size scale applied to the template, > 0
  Vec3 velocity_m_s{};
  Vec3 angular_velocity_rad_s{};
};

/// Why a run stopped.
struct SimulationError {
  enum class Kind { not_finite, speed, overlap };
  Kind kind = Kind::not_finite;
  ParticleId particle = 0;  ///< stable id of the offending particle
  double time_s = 0.0;
  std::string message;
};

/// Energies of the current state (the elastic part is the Hertz normal and tangential springs;
/// JKR adhesion energy is not included).
struct EnergyReport {
  double translational_J = 0.0;
  double rotational_J = 0.0;
  double gravitational_J = 0.0;  ///< -sum m g.x
  double elastic_J = 0.0;
  double bond_J = 0.0;  ///< the intact bonds' four springs (bond_elastic_energy_J)
  [[nodiscard]] double total_J() const { return translational_J + rotational_J + gravitational_J + elastic_J + bond_J; }
};

/// Which sphere pairs `World::form_bonds` glues together.
struct BondSelection {
  /// EDEM's contact radius: bond where centre distance < factor (r_i + r_j); in (0, 2]
  double contact_radius_factor = 1.1;
  /// only pairs whose two spheres are of these materials (empty: any material)
  std::vector<MaterialId> materials{};
  /// also bond two fixed spheres (prescribed-motion tests; a bond cannot move them)
  bool include_fixed_pairs = false;
};

/// One intact bond as of the last force evaluation, for tests and output.
struct BondInfo {
  ParticleId a = 0, b = 0;        ///< stable ids, a < b; vectors are a's view
  Vec3 force_N{};                 ///< bond force on a (b receives the negative)
  Vec3 moment_Nm{};               ///< twisting + bending moment on a (b receives the negative)
  double normal_force_N = 0.0;    ///< > 0 tension, < 0 compression
  double normal_stress_Pa = 0.0;  ///< sigma of Liu et al. 2023, Eq. 12
  double shear_stress_Pa = 0.0;   ///< tau of Liu et al. 2023, Eq. 13
};

/// Bonds broken since formation, by the criterion that failed (Liu et al. 2023, Eqs. 12-13).
struct BondBreakage {
  std::size_t normal = 0;  ///< sigma (tension + bending) exceeded sigma_max
  std::size_t shear = 0;   ///< tau (shear + twist) exceeded tau_max
  [[nodiscard]] std::size_t total() const { return normal + shear; }
};

class World {
 public:
  explicit World(WorldSettings settings = {});

  // ---- build ----
  /// Adds a material; validated at `initialize()`.
  MaterialId add_material(const Material& material);
  /// Sets the interaction of a material pair (symmetric). Every pair in use must be set.
  void set_pair_properties(MaterialId a, MaterialId b, const PairProperties& properties);
  /// Adds a sphere (mass and inertia from its material density); returns its stable id.
  ParticleId add_sphere(const SphereSpec& sphere);
  /// Registers a clump template; its union mass properties are computed here (voxels).
  TemplateId add_clump_template(const ClumpTemplate& shape);
  /// Adds a rigid clump; its spheres get sphere ids too (contacts between them are ignored).
  ClumpId add_clump(const ClumpSpec& clump);
  /// Adds a named wall of `material` moving with `velocity_m_s`.
  WallId add_wall(std::string name, WallShape shape, MaterialId material, Vec3 velocity_m_s = {});
  /// Adds the five rectangles of an open-top box [lo, hi] (floor and four sides); returns the
  /// first wall id (floor), the sides follow as -x, +x, -y, +y.
  WallId add_open_box(const std::string& name, Vec3 lo_m, Vec3 hi_m, MaterialId material);

  /// Adds a rigid triangle-mesh wall (core/world_mesh.cpp; e.g. from load_stl) of `material`
  /// moving with `motion`; torques and the spin axis refer to `reference_point_m` (default: the
  /// centre of the mesh's box). Contacts go through the wall laws, one per touched surface patch
  /// (TriangleMesh::select_contacts). The energy readout leaves meshes out.
  MeshId add_mesh(std::string name, const std::vector<Triangle>& triangles, MaterialId material, MeshMotion motion = {},
                  std::optional<Vec3> reference_point_m = {});

  /// Validates the scene, fixes the time step, builds neighbour lists and the first forces.
  void initialize();

  // ---- run ----
  /// One velocity-Verlet step. Returns false (and records `error()`) if the run diverged.
  bool step();
  /// Steps until the time has advanced by `duration_s` (rounded to whole steps) or an error.
  bool advance(double duration_s);
  /// Changes a mesh's prescribed motion (allowed between steps).
  void set_mesh_motion(MeshId mesh, MeshMotion motion);
  /// Changes a wall's prescribed velocity (allowed between steps).
  void set_wall_velocity(WallId wall, Vec3 velocity_m_s);
  /// Puts a plane or rectangle wall under force control (or back to its prescribed velocity
  /// with std::nullopt). Validated at initialize(), or immediately once initialized.
  void set_wall_servo(WallId wall, std::optional<ServoControl> servo);
  /// Forces a neighbour rebuild and particle re-sort before the next force evaluation.
  void request_rebuild() { rebuild_requested_ = true; }
  /// Hertz-Mindlin with Bonding (contact/bond.hpp): glues every selected pair within the
  /// contact radius, not of one clump, not already bonded, with unstressed bonds of `bond`.
  /// After initialize(), between steps (bonds form at a chosen time); may be called again (a
  /// second bond set, other properties). Returns the number of bonds formed. Throws
  /// std::invalid_argument (nothing formed) for invalid properties or selection, or if a bond
  /// would be too stiff for the time step: every bonded pair needs 1/omega >= 5 dt, omega its
  /// stiffest bond mode (normal, shear with rotation, twist, bending).
  std::size_t form_bonds(const BondProperties& bond, const BondSelection& selection = {});

  // ---- read ----
  [[nodiscard]] double time_s() const { return time_s_; }
  [[nodiscard]] double time_step_s() const { return dt_; }
  [[nodiscard]] double rayleigh_time_step_s() const { return rayleigh_dt_; }
  [[nodiscard]] std::uint64_t steps() const { return steps_; }
  [[nodiscard]] std::size_t particle_count() const { return p_.size(); }
  [[nodiscard]] Vec3 position_m(ParticleId id) const { return p_.position_m[slot_[id]]; }
  /// Velocity at the current (full) step.
  [[nodiscard]] Vec3 velocity_m_s(ParticleId id) const { return velocity_at(slot_[id]); }
  [[nodiscard]] Vec3 angular_velocity_rad_s(ParticleId id) const { return omega_at(slot_[id]); }
  /// Total force of the last evaluation (contacts + gravity; fixed spheres: contacts only).
  [[nodiscard]] Vec3 force_N(ParticleId id) const { return p_.force_N[slot_[id]]; }
  [[nodiscard]] double radius_m(ParticleId id) const { return p_.radius_m[slot_[id]]; }
  [[nodiscard]] double mass_kg(ParticleId id) const { return p_.mass_kg[slot_[id]]; }
  [[nodiscard]] std::size_t clump_count() const { return clumps_.size(); }
  /// The clump a sphere belongs to, if any.
  [[nodiscard]] std::optional<ClumpId> clump_of(ParticleId id) const {
    const std::uint32_t b = p_.body[slot_[id]];
    return b == Particles::kNoBody ? std::nullopt : std::optional<ClumpId>(b);
  }
  [[nodiscard]] std::size_t wall_count() const { return walls_.size(); }
  [[nodiscard]] Vec3 clump_position_m(ClumpId c) const { return clumps_[c].position_m; }
  [[nodiscard]] Vec3 clump_velocity_m_s(ClumpId c) const;
  [[nodiscard]] Vec3 clump_angular_velocity_rad_s(ClumpId c) const;
  [[nodiscard]] Vec3 clump_angular_momentum(ClumpId c) const;  ///< world frame, kg m^2/s
  [[nodiscard]] Quaternion clump_orientation(ClumpId c) const {
    return clumps_[c].orientation;
  }  ///< principal -> world
  [[nodiscard]] double clump_mass_kg(ClumpId c) const { return clumps_[c].mass_kg; }
  [[nodiscard]] Vec3 clump_principal_inertia_kg_m2(ClumpId c) const { return clumps_[c].inertia_kg_m2; }
  [[nodiscard]] const std::vector<ParticleId>& clump_spheres(ClumpId c) const { return clumps_[c].members; }
  /// Total force the particles exert on a wall at the last evaluation.
  [[nodiscard]] Vec3 wall_force_N(WallId wall) const { return walls_[wall].force_N; }
  /// Total torque on a wall about its reference point (plane point / shape centre).
  [[nodiscard]] Vec3 wall_torque_Nm(WallId wall) const { return walls_[wall].torque_Nm; }
  [[nodiscard]] const WallShape& wall_shape(WallId wall) const { return walls_[wall].shape; }
  [[nodiscard]] const std::string& wall_name(WallId wall) const { return walls_[wall].name; }
  [[nodiscard]] std::size_t mesh_count() const { return meshes_.size(); }
  /// Total force and torque (about the reference point) the particles exert on a mesh, and its
  /// contacts, at the last evaluation.
  [[nodiscard]] Vec3 mesh_force_N(MeshId mesh) const { return meshes_[mesh].force_N; }
  [[nodiscard]] Vec3 mesh_torque_Nm(MeshId mesh) const { return meshes_[mesh].torque_Nm; }
  [[nodiscard]] std::size_t mesh_contact_count(MeshId mesh) const { return meshes_[mesh].contacts; }
  [[nodiscard]] Vec3 mesh_position_m(MeshId mesh) const { return meshes_[mesh].position_m; }  ///< reference point
  [[nodiscard]] Quaternion mesh_orientation(MeshId mesh) const { return meshes_[mesh].orientation; }
  /// The mesh's triangles where it is now (world frame).
  [[nodiscard]] std::vector<Triangle> mesh_triangles_m(MeshId mesh) const;
  /// Number of particle-particle plus particle-wall contacts at the last evaluation.
  [[nodiscard]] std::size_t contact_count() const { return contacts_ + wall_contacts_; }
  /// Particle-particle contacts only.
  [[nodiscard]] std::size_t pair_contact_count() const { return contacts_; }
  /// Particle-wall contacts only (meshes included).
  [[nodiscard]] std::size_t wall_contact_count() const { return wall_contacts_; }
  [[nodiscard]] std::uint64_t neighbor_rebuilds() const { return rebuilds_; }
  /// Pair and wall contacts summed over the steps run (each step's count after its forces): per
  /// particle-step, the contact density that sets what a step costs (docs/PERFORMANCE.md).
  [[nodiscard]] std::uint64_t pair_contact_steps() const { return pair_contact_steps_; }
  [[nodiscard]] std::uint64_t wall_contact_steps() const { return wall_contact_steps_; }
  /// Bonds intact after the last force evaluation.
  [[nodiscard]] std::size_t intact_bond_count() const { return bonds_.a.size(); }
  /// Bonds broken since formation (cumulative over all form_bonds calls).
  [[nodiscard]] std::size_t broken_bond_count() const { return broken_.total(); }
  /// The broken bonds by cause.
  [[nodiscard]] const BondBreakage& bond_breakage() const { return broken_; }
  /// The intact bonds, sorted by (a, b).
  [[nodiscard]] std::vector<BondInfo> bonds() const;
  [[nodiscard]] const std::optional<SimulationError>& error() const { return error_; }
  [[nodiscard]] EnergyReport energy() const;
  /// The pair law of two materials (after initialize()).
  [[nodiscard]] const PairLaw& pair_law(MaterialId a, MaterialId b) const { return laws_[a * materials_.size() + b]; }

 private:
  struct WallResponse {                     // one candidate's wall contact, computed apart from its application
    Vec3 normal{}, force_N{}, torque_Nm{};  // torque on the particle: lever arm and rolling
    double lever_m = 0.0, overlap_m = 0.0, rolling_magnitude_Nm = 0.0;
    bool in_contact = false;  // whether the rest holds a contact
  };
  struct Wall {
    std::string name;
    WallShape shape;
    MaterialId material = 0;
    Vec3 velocity_m_s{};
    std::optional<ServoControl> servo;
    Vec3 force_N{};
    Vec3 torque_Nm{};
    std::vector<std::uint32_t> candidates;  ///< particle slots within reach (rebuilt with the list)
    std::vector<ContactHistory> history;    ///< parallel to candidates, particle's view
    std::vector<WallResponse> responses;    ///< parallel to candidates, threads only (wall_forces)
  };
  struct WallPiece {  // candidates [begin, end) of one wall: part of a task of the threaded wall loop
    std::uint32_t wall = 0, begin = 0, end = 0;
  };
  struct MeshWall {
    std::string name;
    TriangleMesh mesh;  // body frame: vertices relative to the reference point
    MaterialId material = 0;
    Vec3 position_m{};         // reference point, world
    Quaternion orientation{};  // body -> world
    MeshMotion motion;
    Vec3 force_N{}, torque_Nm{};
    std::size_t contacts = 0;
    // its own Verlet skin check (refresh_moved_meshes): the candidates are refound when the
    // mesh's fastest point plus the particles have travelled a skin since they were found
    double grow_m = 0.0;                      // r_max + the largest reach to this mesh
    double travel_m = 0.0;                    // of the fastest mesh point since then
    double particle_travel_at_build_m = 0.0;  // travel_since_build_m_ then
    // candidates (rebuilt with the lists or by refresh_moved_meshes): particle slots, each with
    // the triangles in reach [first[g], first[g + 1]) and one history per (particle, triangle),
    // particle's view
    std::vector<std::uint32_t> particle, first, triangle;
    std::vector<ContactHistory> history;
  };
  struct TemplateData {
    ClumpTemplate shape;
    MassProperties mass;
  };
  struct Clump {
    std::vector<ParticleId> members;                        // stable sphere ids
    std::vector<Vec3> offsets_m;                            // member centres from the centre of mass, principal frame
    Vec3 position_m{}, velocity_m_s{}, angular_momentum{};  // world; mid-step once stepping
    Quaternion orientation{};                               // principal frame -> world
    Vec3 inertia_kg_m2{};                                   // principal moments
    double mass_kg = 0.0;
  };
  struct Load {
    Vec3 force_N{}, torque_Nm{};
  };
  struct Failure {  // recorded inside the loop, turned into a SimulationError after it
    bool set = false;
    SimulationError::Kind kind = SimulationError::Kind::not_finite;
    std::uint32_t slot = 0;
    double value = 0.0;
  };

  struct Chunk {  // rows [begin, end) of one work unit; its reactions reach rows up to halo_end
    std::uint32_t begin = 0, end = 0, halo_end = 0;
  };

  ParticleId push_sphere(const SphereSpec& s, double mass, double inertia, bool integrated, std::uint32_t body);
  Load clump_load(const Clump& c) const;
  double integrate_clumps(const std::vector<Load>& loads, double kick);
  Vec3 clump_omega(const Clump& c, const Vec3& angular_momentum) const;
  void validate_servo(const Wall& w) const;
  void validate_settings() const;
  void make_pair_laws(const std::vector<char>& used_mat, double r_max);
  void choose_time_step(const std::vector<char>& used_mat, const std::vector<double>& r_min_of);
  void rebuild_neighbors();
  struct PreviousEntry {  // a pair's entry in the previous list (previous_entry)
    static constexpr std::uint32_t kNone = 0xffffffffu;
    std::uint32_t e = kNone;
    bool reversed = false;  // listed then in the other particle's row
  };
  void build_pair_list(double partner_reach_m);
  void list_rows(std::uint32_t begin, std::uint32_t end, double partner_reach_m, PairList& out) const;
  void list_pair(std::uint32_t i, std::uint32_t j, bool jkr, PairList& out) const;
  struct NearSlots {  // a row's stencil slots within the rebuild's bound (near_slots)
    std::size_t size = 0;
    std::vector<std::uint32_t> candidate;  // the stencil's slots, all runs in one
    std::vector<std::uint32_t> slot;
    std::vector<double> distance2_m2;
  };
  void near_slots(std::uint32_t i, double bound_m, NearSlots& near) const;
  PreviousEntry previous_entry(std::uint32_t id_view, std::uint32_t id_other) const;
  void find_wall_candidates(const std::vector<SavedHistory>& saved_wall, double r_max);
  void partition_rows();
  void partition_walls();
  std::vector<SavedHistory> save_mesh_histories() const;
  void find_mesh_candidates(const std::vector<SavedHistory>& saved, double r_max);
  SavedHistory save_mesh_history(const MeshWall& m) const;
  void find_candidates_of(MeshWall& m, const SavedHistory& saved, double particle_travel_m);
  void refresh_moved_meshes();
  void hand_over_histories(MeshWall& m, std::size_t g, const Vec3& xb, const std::vector<MeshTouch>& touches);
  void move_meshes(double dt);
  template <NormalModel N, RollingModel R>
  void mesh_forces();
  PairConstants pair_constants(std::size_t i, std::size_t j, bool jkr) const;
  template <NormalModel N, RollingModel R>
  std::size_t pair_rows(const Chunk& chunk);
  template <NormalModel N, RollingModel R>
  std::size_t resolve_and_scatter(const PairLaw& law, ContactBatch& b);
  void compute_forces();
  double particle_pass(std::size_t begin, std::size_t end, double kick);
  ThreadTeam& team();
  void bond_forces();
  std::vector<std::uint64_t> bond_candidates(const BondSelection& sel, const std::vector<char>& selected,
                                             const std::vector<std::uint64_t>& existing) const;
  void check_bond_time_step(const BondLaw& law, const BondProperties& bond,
                            const std::vector<std::uint64_t>& fresh) const;
  void merge_bonds(const BondLaw& law, const std::vector<std::uint64_t>& existing,
                   const std::vector<std::uint64_t>& fresh);
  template <NormalModel N, RollingModel R>
  void pair_forces();
  template <NormalModel N, RollingModel R>
  void wall_forces();
  template <NormalModel N, RollingModel R, class Shape>
  void wall_responses(Wall& wall, const Shape& shape, std::size_t begin, std::size_t end);
  template <NormalModel N, RollingModel R>
  void store_wall_batch(Wall& wall, const PairLaw& law, ContactBatch& b);
  template <RollingModel R>
  void apply_wall_response(Wall& wall, std::uint32_t i, const WallResponse& c, const Vec3& ref);
  template <NormalModel N, RollingModel R>
  void wall_piece(const WallPiece& piece);
  template <RollingModel R>
  void apply_wall_responses();
  Vec3 rolling_torque(std::size_t slot, double kick_s) const;
  Vec3 velocity_at(std::size_t slot) const;
  Vec3 omega_at(std::size_t slot) const;
  bool finish_step();
  void record(SimulationError::Kind kind, std::uint32_t slot, double value);

  WorldSettings settings_;
  std::vector<Material> materials_;
  std::vector<std::optional<PairProperties>> pair_props_;  // n_mat x n_mat, symmetric
  std::vector<PairLaw> laws_;                              // n_mat x n_mat
  std::vector<double> reach_;                              // max_gap_m + skin, n_mat x n_mat
  Particles p_;
  std::vector<std::uint32_t> slot_;  // stable id -> slot
  std::vector<Wall> walls_;
  std::vector<MeshWall> meshes_;
  std::vector<MeshTouch> mesh_touches_;   // scratch of mesh_forces
  std::vector<std::uint32_t> mesh_near_;  // scratch of find_candidates_of
  std::vector<TemplateData> templates_;
  std::vector<Clump> clumps_;
  std::vector<Load> clump_loads_;  // scratch of step()
  PairList pairs_;
  // the list before the last rebuild and its slots: histories carry over by a look into the old
  // row (a few entries), not a sort of every contact (rebuild_neighbors)
  PairList previous_pairs_;
  std::vector<std::uint32_t> previous_slot_;
  BondList bonds_;
  BondBreakage broken_;
  std::vector<Chunk> chunks_;                   // partition_rows(): two colours, even and odd chunks
  std::vector<WallPiece> wall_pieces_;          // threads only (partition_walls)
  std::vector<std::uint32_t> wall_task_first_;  // the pieces of each wall task, threads only
  std::vector<PairList> list_blocks_;           // threads: the rows of each block (build_pair_list)
  std::vector<std::size_t> chunk_contacts_;     // per chunk, summed in chunk order
  std::vector<double> block_max_v2_;            // per particle block of the fused pass
  std::unique_ptr<ThreadTeam> team_;            // settings_.threads > 1 only, made on first use
  CellGrid grid_;
  bool initialized_ = false;
  bool rebuild_requested_ = false;
  bool synchronized_ = true;  // stored velocities are at the full step (before the first step)
  double dt_ = 0.0, rayleigh_dt_ = 0.0, skin_ = 0.0, time_s_ = 0.0;
  double travel_since_build_m_ = 0.0;  // bound on any particle's displacement since the build
  double wall_travel_since_build_m_ = 0.0;
  std::uint64_t steps_ = 0, rebuilds_ = 0;
  std::uint64_t pair_contact_steps_ = 0, wall_contact_steps_ = 0;
  bool scan_pair_list_ = false;  // the pair loop's choice (PairLoop), made at each rebuild
  std::size_t contacts_ = 0, wall_contacts_ = 0;
  Failure failure_;
  std::optional<SimulationError> error_;
};

}  // namespace soilcal::core
