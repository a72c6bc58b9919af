include(GoogleTest)

# One test executable per library; each test case is registered with CTest.
function(soilcal_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SOILCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(core)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/rigs/CMakeLists.txt)
  add_subdirectory(rigs)
endif()
add_subdirectory(doe)
add_subdirectory(store)
add_subdirectory(service)
add_subdirectory(slurm)
add_subdirectory(web)
