# soilcal_core: the DEM engine. Depends on Eigen only (never on JSON, SQLite or HTTP).
add_library(soilcal_core
  material.cpp
  contact/bond.cpp
  shape.cpp
  time_step.cpp
  neighbors/cell_grid.cpp
  world.cpp
  world_build.cpp
  world_integrate.cpp
  world_neighbours.cpp
  world_forces.cpp
  world_bonds.cpp
  world_mesh.cpp
  walls/stl.cpp
  walls/triangle_mesh.cpp
  walls/mesh_vtk.cpp
  thread_team.cpp
  vtk_writer.cpp
  scenes/settle_scene.cpp
  scenes/aor_bench.cpp
)
target_include_directories(soilcal_core PUBLIC ${PROJECT_SOURCE_DIR})
# The batched pair loop (contact_batch.hpp) vectorises only if the compiler may evaluate both
# sides of a select and call no libm for sqrt: neither flag changes a computed value (no FP
# traps are enabled, and errno of sqrt is never read).
set_source_files_properties(world_forces.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
target_link_libraries(soilcal_core PUBLIC Eigen3::Eigen)
# Threads of the pair loop and the particle pass (settings.threads): the engine's own team
# (thread_team.hpp), std::thread and futex waits, no OpenMP runtime.
target_link_libraries(soilcal_core PUBLIC Threads::Threads)
