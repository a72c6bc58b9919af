soilcal_test(store_tests
  database_test.cpp
)
target_link_libraries(store_tests PRIVATE soilcal_store)
