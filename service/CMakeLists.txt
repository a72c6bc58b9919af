# soilcal_service: the thin shell (CLI, HTTP API, campaign pipeline, executors) and the binary.
add_library(soilcal_service
  cli/arguments.cpp
  cli/anova_report.cpp
  cli/doe_command.cpp
  cli/serve_command.cpp
  cli/run_command.cpp
  cli/tillage_command.cpp
  cli/console_progress.cpp
  cli/synth_command.cpp
  cli/bench_command.cpp
  json/doe_json.cpp
  json/rig_json.cpp
  json/analysis_json.cpp
  json/tillage_json.cpp
  json/evidence_json.cpp
  campaign/campaign_spec.cpp
  campaign/measurements.cpp
  campaign/number_list.cpp
  campaign/tillage_request.cpp
  campaign/synthetic_measurements.cpp
  exec/thread_pool_executor.cpp
  exec/slurm_executor.cpp
  exec/subprocess.cpp
  exec/point_job.cpp
  exec/run_provenance.cpp
  pipeline/stage_kind.cpp
  pipeline/stage_common.cpp
  pipeline/stage_registry.cpp
  pipeline/tillage_stage.cpp
  pipeline/pilot_stage.cpp
  pipeline/screening_stage.cpp
  pipeline/path_stage.cpp
  pipeline/path_check_stage.cpp
  pipeline/seed_noise.cpp
  pipeline/surface_stage.cpp
  pipeline/verify_stage.cpp
  pipeline/effect_catalogue.cpp
  pipeline/validation_common.cpp
  pipeline/shear_validation_stage.cpp
  pipeline/effects_stage.cpp
  pipeline/recalibration_stage.cpp
  pipeline/confirmation_stage.cpp
  pipeline/validation_report.cpp
  pipeline/campaign_result.cpp
  pipeline/stage_csv.cpp
  pipeline/verification_diagnosis.cpp
  pipeline/orchestrator.cpp
  pipeline/progress.cpp
  http/campaign_api.cpp
  http/json_body.cpp
  http/http_server.cpp
)
target_include_directories(soilcal_service PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(soilcal_service PUBLIC soilcal_doe soilcal_store soilcal_core nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::HTTPLIB Threads::Threads)
target_compile_definitions(soilcal_service PRIVATE SOILCAL_WEB_DIR="${PROJECT_SOURCE_DIR}/web")

# `soilcal --version` names the git commit: a script run on every build rewrites build_info.cpp
# only when the commit (or its dirty flag) changes, so a new commit recompiles that one file and
# relinks what links soilcal_service, nothing else.
set(SOILCAL_BUILD_INFO ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp)
add_custom_target(soilcal_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${SOILCAL_BUILD_INFO}
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/build_info.cmake
  BYPRODUCTS ${SOILCAL_BUILD_INFO}
  VERBATIM)

# In the library, not only the binary: every run records the build that computed it
# (exec/run_provenance.cpp).
target_sources(soilcal_service PRIVATE ${SOILCAL_BUILD_INFO})
add_dependencies(soilcal_service soilcal_build_info)
target_compile_definitions(soilcal_service PRIVATE SOILCAL_MARCH="${SOILCAL_ARCH}")

add_executable(soilcal main.cpp)
target_link_libraries(soilcal PRIVATE soilcal_service)
