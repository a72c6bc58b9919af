# Benchmarks (not tests): the settle problem of issue 3. bench/run_settle.sh drives it against
# LIGGGHTS and LAMMPS.
add_executable(soilcal_bench_settle settle_main.cpp)
target_link_libraries(soilcal_bench_settle PRIVATE soilcal_core)

# Rig benchmark of issue 4: one AoR run or DS point of a preset, timed (docs/PERFORMANCE.md).
add_executable(soilcal_bench_rig rig_main.cpp)
target_link_libraries(soilcal_bench_rig PRIVATE soilcal_core)
