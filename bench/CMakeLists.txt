# Benchmarks (not tests): the settle problem of issue 3. bench/run_settle.sh drives it against
# LIGGGHTS and LAMMPS.
add_executable(soilcal_bench_settle settle_main.cpp)
target_link_libraries(soilcal_bench_settle PRIVATE soilcal_core)
