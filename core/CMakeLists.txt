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
  contact/contact_kernels.cpp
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

# The contact kernel (contact/contact_kernels.hpp): contact_kernels_isa.cpp compiled once per
# instruction set, each copy in its own namespace, all without FMA contraction so that every copy
# gives the same bits (the flags come after the directory's -march and -ffp-contract, and win).
set(SOILCAL_KERNEL_FLAGS -ffp-contract=off -fno-math-errno -fno-trapping-math)
add_library(soilcal_kernel_portable OBJECT contact/contact_kernels_isa.cpp)
target_compile_definitions(soilcal_kernel_portable PRIVATE SOILCAL_KERNEL_NS=portable)
target_compile_options(soilcal_kernel_portable PRIVATE ${SOILCAL_KERNEL_FLAGS})
set(SOILCAL_KERNEL_OBJECTS $<TARGET_OBJECTS:soilcal_kernel_portable>)
set(SOILCAL_KERNEL_TARGETS soilcal_kernel_portable)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_library(soilcal_kernel_avx512 OBJECT contact/contact_kernels_isa.cpp)
  target_compile_definitions(soilcal_kernel_avx512 PRIVATE SOILCAL_KERNEL_NS=avx512)
  target_compile_options(soilcal_kernel_avx512 PRIVATE ${SOILCAL_KERNEL_FLAGS} -march=x86-64-v4)
  list(APPEND SOILCAL_KERNEL_OBJECTS $<TARGET_OBJECTS:soilcal_kernel_avx512>)
  list(APPEND SOILCAL_KERNEL_TARGETS soilcal_kernel_avx512)
  set_source_files_properties(contact/contact_kernels.cpp PROPERTIES COMPILE_DEFINITIONS SOILCAL_AVX512_KERNEL)
endif()
foreach(k IN LISTS SOILCAL_KERNEL_TARGETS)
  target_include_directories(${k} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${k} PRIVATE Eigen3::Eigen)
endforeach()
target_sources(soilcal_core PRIVATE ${SOILCAL_KERNEL_OBJECTS})
target_link_libraries(soilcal_core PUBLIC Eigen3::Eigen)
# Threads of the pair loop and the particle pass (settings.threads): the engine's own team
# (thread_team.hpp), std::thread and futex waits, no OpenMP runtime.
target_link_libraries(soilcal_core PUBLIC Threads::Threads)
