# soilcal_store: SQLite persistence (the only place SQL is written).
add_library(soilcal_store
  database.cpp
  schema.cpp
  campaign_store.cpp
)
target_include_directories(soilcal_store PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(soilcal_store PUBLIC SQLite::SQLite3)
