soilcal_test(service_tests
  doe_cli_test.cpp
  campaign_spec_test.cpp
  campaign_store_test.cpp
  http_api_test.cpp
  ../doe/paper_tables.cpp
)
target_link_libraries(service_tests PRIVATE soilcal_service PkgConfig::HTTPLIB)
target_compile_definitions(service_tests PRIVATE SOILCAL_BINARY="$<TARGET_FILE:soilcal>")
add_dependencies(service_tests soilcal)
