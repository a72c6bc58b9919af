soilcal_test(service_tests
  doe_cli_test.cpp
  campaign_spec_test.cpp
  subprocess_test.cpp
  campaign_store_test.cpp
  http_api_test.cpp
  stage_csv_test.cpp
  validation_stage_test.cpp
  stage_registry_test.cpp
  pilot_stage_test.cpp
  surface_refit_test.cpp
  surface_sizing_test.cpp
  screening_rounds_test.cpp
  tillage_stage_test.cpp
  tillage_request_test.cpp
  ../doe/paper_tables.cpp
)
target_link_libraries(service_tests PRIVATE soilcal_service PkgConfig::HTTPLIB)
target_compile_definitions(service_tests PRIVATE SOILCAL_BINARY="$<TARGET_FILE:soilcal>")
add_dependencies(service_tests soilcal)

# A long test of the real `soilcal serve` over HTTP (tests/service/service_process.hpp): runs alone.
function(soilcal_server_test name source timeout_s)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE GTest::gtest_main PkgConfig::HTTPLIB nlohmann_json::nlohmann_json Threads::Threads)
  target_compile_definitions(${name} PRIVATE SOILCAL_BINARY="$<TARGET_FILE:soilcal>")
  add_dependencies(${name} soilcal)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES RUN_SERIAL TRUE TIMEOUT ${timeout_s})
endfunction()

# Hostile clients (issue 13): a 20 s fuzz with concurrent create/cancel/delete, 200 idle
# sockets, a gzip bomb (docs/SECURITY.md). About 30 s in all.
find_package(ZLIB REQUIRED)
soilcal_server_test(hostile_tests hostile_test.cpp 180)
target_link_libraries(hostile_tests PRIVATE ZLIB::ZLIB)

# A whole (small) campaign with a kill -9 in the middle.
soilcal_server_test(restart_tests restart_test.cpp 1500)

# One quick AoR run and one two-point shear series through the binary (~20 s).
soilcal_test(run_cli_tests run_cli_test.cpp cli_help_test.cpp)
target_link_libraries(run_cli_tests PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(run_cli_tests PRIVATE SOILCAL_BINARY="$<TARGET_FILE:soilcal>")
add_dependencies(run_cli_tests soilcal)

# The validation loop through the service on synthetic data with a hidden effect (issue 6).
soilcal_server_test(hidden_effect_tests hidden_effect_test.cpp 2400)

# Which machine changes keep a run's bits (issue 11): two quick AoR points through the binary.
soilcal_test(reproducibility_tests reproducibility_test.cpp)
target_link_libraries(reproducibility_tests PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(reproducibility_tests PRIVATE SOILCAL_BINARY="$<TARGET_FILE:soilcal>" SOILCAL_ARCH="${SOILCAL_ARCH}")
add_dependencies(reproducibility_tests soilcal)

# Stage and state names spelled only in the registry and the state mapping (issue 12).
soilcal_test(pipeline_literals_tests pipeline_literals_test.cpp)

# The tillage rig through the service (issue 18): four quick pulls on a done campaign (~40 s).
soilcal_server_test(tillage_service_tests tillage_service_test.cpp 600)
target_link_libraries(tillage_service_tests PRIVATE soilcal_service)
