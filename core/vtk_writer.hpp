#pragma once
/// VTK output readable by ParaView: particles as points (radius, velocity, force, stable id,
/// clump id) and walls as surfaces, in legacy VTK or XML (.vtu) form, and time series of .vtu
/// frames with a .pvd collection. The stream writers open no files; VtkSeries writes a directory.

#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "core/world.hpp"

namespace soilcal::core {

/// POLYDATA of the spheres: POINTS at the centres, point data `radius_m` (scalar), `velocity_m_s`
/// (vector), `id` and `clump_id` (-1 for a free sphere). Use ParaView's Glyph filter with
/// "Scale Array = radius_m" and scale factor 2 to draw them as spheres.
void write_particles_vtk(std::ostream& out, const World& world);

/// POLYDATA of the walls: rectangles as quads, a plane as a `plane_half_size_m` square around
/// its point, a cylinder as `segments` quads; cell data `wall` (index).
void write_walls_vtk(std::ostream& out, const World& world, double plane_half_size_m = 0.1, int segments = 48);

/// The same spheres as an XML UnstructuredGrid (.vtu) of vertex cells, point data `radius_m`,
/// `velocity_m_s`, `force_N` (last evaluation: contacts + gravity), `id` and `clump_id` (the
/// body a clump member belongs to, -1 for a free sphere).
void write_particles_vtu(std::ostream& out, const World& world);

/// The walls as an XML UnstructuredGrid (.vtu) of quads (as write_walls_vtk), cell data `wall`.
void write_walls_vtu(std::ostream& out, const World& world, double plane_half_size_m = 0.1, int segments = 48);

/// One entry of a .pvd collection: a data file (relative to the .pvd) at a simulated time.
struct PvdEntry {
  double time_s = 0.0;
  std::string file;
};
void write_pvd(std::ostream& out, const std::vector<PvdEntry>& entries);

/// A ParaView time series in a directory. Each frame is `<stem>_particles_NNNNN.vtu` and
/// `<stem>_walls_NNNNN.vtu`, listed with their simulated times in `<stem>_particles.pvd` and
/// `<stem>_walls.pvd`; both collections are rewritten after every frame, so a run stopped
/// halfway leaves a readable series, and the last frame is the latest state.
class VtkSeries {
 public:
  /// Creates `dir` if needed; throws std::runtime_error if it cannot.
  VtkSeries(std::filesystem::path dir, std::string stem);
  /// Writes a frame of `world`, unless the previous frame is of the same step (a phase end that
  /// falls on a periodic frame). Throws std::runtime_error naming a file it cannot write.
  void write(const World& world);
  [[nodiscard]] std::size_t frame_count() const { return particle_frames_.size(); }
  [[nodiscard]] std::filesystem::path particles_pvd() const { return dir_ / (stem_ + "_particles.pvd"); }
  [[nodiscard]] std::filesystem::path walls_pvd() const { return dir_ / (stem_ + "_walls.pvd"); }

 private:
  std::filesystem::path dir_;
  std::string stem_;
  std::vector<PvdEntry> particle_frames_, wall_frames_;
  std::uint64_t last_step_ = 0;
};

}  // namespace soilcal::core
