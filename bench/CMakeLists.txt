# Benchmarks (not tests): the settle problem of issue 3. bench/run_settle.sh drives it against
# LIGGGHTS and LAMMPS.
add_executable(soilcal_bench_settle settle_main.cpp)
target_link_libraries(soilcal_bench_settle PRIVATE soilcal_core)

# Rig benchmark of issue 4: one AoR run or DS point of a preset, timed (docs/PERFORMANCE.md).
add_executable(soilcal_bench_rig rig_main.cpp)
target_link_libraries(soilcal_bench_rig PRIVATE soilcal_core)

# Mesh wall cost of issue 18: an open box of rectangles against closed triangle-mesh boxes
# (docs/MESH.md).
add_executable(soilcal_bench_mesh_wall mesh_wall_main.cpp)
target_link_libraries(soilcal_bench_mesh_wall PRIVATE soilcal_core)
# Draft-force benchmark of the default tillage bin (issue 18, docs/MESH.md).
add_executable(soilcal_bench_tillage tillage_main.cpp)
target_link_libraries(soilcal_bench_tillage PRIVATE soilcal_core)

# Resolution study of issue 14: the quick AoR preset rescaled to a particle radius
# (bench/aor_resolution.sh, docs/RESOLUTION.md).
# It prints the result through service/json/rig_json.cpp (compiled in: that file needs only
# core, doe (the shear envelopes) and nlohmann-json, not the whole service library).
add_executable(soilcal_bench_aor_resolution aor_resolution_main.cpp ${PROJECT_SOURCE_DIR}/service/json/rig_json.cpp)
target_include_directories(soilcal_bench_aor_resolution PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(soilcal_bench_aor_resolution PRIVATE soilcal_core soilcal_doe nlohmann_json::nlohmann_json)

# DS resolution study of issue 14 part 5: one direct shear test at a radius and shear speed
# (bench/shear_resolution.sh, docs/RESOLUTION.md).
add_executable(soilcal_bench_shear_resolution shear_resolution_main.cpp)
target_link_libraries(soilcal_bench_shear_resolution PRIVATE soilcal_core)

# Reproducibility (issue 11): the surface fit and target solve as hex floats, compared between
# builds for different ISAs by bench/reproducibility.sh.
add_executable(soilcal_bench_doe_bits doe_bits_main.cpp)
target_link_libraries(soilcal_bench_doe_bits PRIVATE soilcal_doe)

# The AoR rig against LAMMPS on the same settled fill (issue 15; bench/aor_lammps.sh,
# docs/PERFORMANCE.md "The AoR against LAMMPS").
add_executable(soilcal_bench_aor_lammps aor_lammps_main.cpp)
target_link_libraries(soilcal_bench_aor_lammps PRIVATE soilcal_core)
