# Tests of the virtual test rigs (core/rigs): measurement on synthetic heaps, packing
# determinism, and quick-preset runs of the AoR rig (the slow part, a few seconds each).
soilcal_test(rigs_tests
  soil_parameters_test.cpp
  heap_measure_test.cpp
  packing_test.cpp
  aor_rig_test.cpp
  aor_effects_test.cpp
  svg_test.cpp
  shear_rig_test.cpp
  bonding_test.cpp
  vtk_output_test.cpp
  tillage_rig_test.cpp
  preset_bias_test.cpp
)
# soilcal_doe: the shear rig's envelope is doe::fit_envelope's (the one Mohr-Coulomb fit)
target_link_libraries(rigs_tests PRIVATE soilcal_core soilcal_doe nlohmann_json::nlohmann_json)
target_compile_definitions(rigs_tests PRIVATE SOILCAL_RESOLUTION_CSV="${PROJECT_SOURCE_DIR}/docs/resolution/aor_resolution.csv"
                                              SOILCAL_CORNERS_CSV="${PROJECT_SOURCE_DIR}/docs/resolution/aor_corners.csv")
