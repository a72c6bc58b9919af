soilcal_test(service_tests
  doe_cli_test.cpp
)
target_link_libraries(service_tests PRIVATE soilcal_service)
target_compile_definitions(service_tests PRIVATE SOILCAL_BINARY="$<TARGET_FILE:soilcal>")
add_dependencies(service_tests soilcal)
