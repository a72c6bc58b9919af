soilcal_test(core_tests
  time_step_test.cpp
  contact_laws_test.cpp
  contact_kernels_test.cpp
  pair_loop_test.cpp
  engine_validation_test.cpp
  readme_example_test.cpp
  clump_test.cpp
  lammps_jkr_test.cpp
  servo_vtk_test.cpp
  liggghts_restitution_test.cpp
  liggghts_rolling_test.cpp
  settle_scene_test.cpp
  bond_test.cpp
  wall_cells_test.cpp
  stencil_runs_test.cpp
  range_error_test.cpp
  mesh_wall_test.cpp
  liggghts_mesh_test.cpp
)
target_link_libraries(core_tests PRIVATE soilcal_core)
target_compile_definitions(core_tests PRIVATE SOILCAL_CORE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
