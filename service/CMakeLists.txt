# soilcal_service: the thin shell (CLI, HTTP API, campaign pipeline, executors) and the binary.
add_library(soilcal_service
  cli/arguments.cpp
  cli/anova_report.cpp
  cli/doe_command.cpp
  json/doe_json.cpp
)
target_include_directories(soilcal_service PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(soilcal_service PUBLIC soilcal_doe soilcal_store soilcal_core nlohmann_json::nlohmann_json)

add_executable(soilcal main.cpp)
target_link_libraries(soilcal PRIVATE soilcal_service)
