#pragma once
/// The World's mesh walls (tools, bins) where they are now, as legacy VTK POLYDATA for
/// ParaView: triangles, cell data `mesh` (index). Next to write_walls_vtk (core/vtk_writer.hpp),
/// which draws the analytic walls; the stream writer opens no files.

#include <ostream>

#include "core/world.hpp"

namespace soilcal::core {

void write_meshes_vtk(std::ostream& out, const World& world);

}  // namespace soilcal::core
