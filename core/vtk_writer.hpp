#pragma once
/// Legacy-VTK output readable by ParaView: particles as points (radius, velocity, stable id,
/// clump id) and walls as surfaces. Writers take a stream: core/ opens no files itself.

#include <ostream>

#include "core/world.hpp"

namespace soilcal::core {

/// POLYDATA of the spheres: POINTS at the centres, point data `radius_m` (scalar), `velocity_m_s`
/// (vector), `id` and `clump_id` (-1 for a free sphere). Use ParaView's Glyph filter with
/// "Scale Array = radius_m" and scale factor 2 to draw them as spheres.
void write_particles_vtk(std::ostream& out, const World& world);

/// POLYDATA of the walls: rectangles as quads, a plane as a `plane_half_size_m` square around
/// its point, a cylinder as `segments` quads; cell data `wall` (index).
void write_walls_vtk(std::ostream& out, const World& world, double plane_half_size_m = 0.1, int segments = 48);

}  // namespace soilcal::core
