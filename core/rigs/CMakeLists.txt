# Virtual test rigs (angle of repose, direct shear): part of soilcal_core, built on the public
# World API only.
target_sources(soilcal_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/soil_parameters.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/soil_shapes.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/packing.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/heap_measure.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/aor_rig.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/presets.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/shear_rig.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/bonding.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/svg.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/tillage_rig.cpp
)
