# Slurm executor tests. They run against real daemons (scripts/slurm_ci.sh start) and skip, with
# the reason, when sinfo is not on PATH or the cluster does not answer. Each test runs simulations
# through the cluster, which has every core of this machine: RUN_SERIAL keeps other suites off it.
add_executable(slurm_tests slurm_executor_test.cpp)
target_link_libraries(slurm_tests PRIVATE soilcal_service GTest::gtest_main)
target_compile_definitions(slurm_tests PRIVATE SOILCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SOILCAL_BINARY="$<TARGET_FILE:soilcal>")
add_dependencies(slurm_tests soilcal)
# Until soilcal_service lists exec/slurm_executor.cpp, compile it into the test directly.
get_target_property(soilcal_service_sources soilcal_service SOURCES)
if(NOT "exec/slurm_executor.cpp" IN_LIST soilcal_service_sources)
  target_sources(slurm_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../service/exec/slurm_executor.cpp)
endif()
gtest_discover_tests(slurm_tests DISCOVERY_TIMEOUT 60 PROPERTIES RUN_SERIAL TRUE TIMEOUT 600)

# Long: a 26-run quick campaign entirely through Slurm with one task scancelled (~4-6 min here).
add_executable(slurm_campaign_tests slurm_campaign_test.cpp)
target_link_libraries(slurm_campaign_tests PRIVATE soilcal_service GTest::gtest_main)
target_compile_definitions(slurm_campaign_tests PRIVATE SOILCAL_BINARY="$<TARGET_FILE:soilcal>")
add_dependencies(slurm_campaign_tests soilcal)
if(NOT "exec/slurm_executor.cpp" IN_LIST soilcal_service_sources)
  target_sources(slurm_campaign_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../service/exec/slurm_executor.cpp)
endif()
gtest_discover_tests(slurm_campaign_tests DISCOVERY_TIMEOUT 60 PROPERTIES RUN_SERIAL TRUE TIMEOUT 1500)
