soilcal_test(core_tests
  time_step_test.cpp
  contact_laws_test.cpp
  engine_validation_test.cpp
  readme_example_test.cpp
  clump_test.cpp
)
target_link_libraries(core_tests PRIVATE soilcal_core)
