cmake_minimum_required(VERSION 3.25)
project(soilcal VERSION 0.1.0 LANGUAGES CXX)

# soilcal: DEM calibration service. One library per top-level folder; dependencies point one
# way: service -> store, doe, core. core/ depends on Eigen only.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Code generation is fixed, not -march=native: a run is bit-for-bit reproducible only where the
# same instructions execute, and -march=native on two CPUs of one "kind" (Zen 3 without AVX-512,
# Zen 4/5 with it) emits different vector code (Eigen's reductions change their summation order
# with the packet width), so one seed gave two campaigns (issue 11, docs/REPRODUCIBILITY.md).
# x86-64-v3 (AVX2 + FMA, every x86 server CPU since 2015) costs ~7 % on the quick AoR against
# AVX-512 on a Zen 5; "native" is for benchmarks on one machine only. FMA contraction is stated, not left to the compiler's default.
# The engine's contact kernel alone is also built for x86-64-v4 and picked at run time: without
# FMA contraction both copies give the same bits (core/CMakeLists.txt, contact_kernels.hpp).
set(SOILCAL_ARCH "x86-64-v3" CACHE STRING "Target ISA passed to -march (x86-64-v3, native, or empty for the compiler's default)")
option(SOILCAL_WERROR "Treat warnings as errors" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=fast)
if(SOILCAL_WERROR)
  add_compile_options(-Werror)
endif()
if(SOILCAL_ARCH)
  add_compile_options(-march=${SOILCAL_ARCH})
  # GCC 12 reports false -Wmaybe-uninitialized inside its own AVX-512 intrinsics when Eigen
  # inlines them (GCC bug 105593); keep the rest of -Wall and make this one not fatal.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Debian ships the C and C++ builds of NLopt with the same config name; ask for the C++ one.
find_package(NLopt CONFIG REQUIRED NAMES nlopt_cxx CONFIGS NLoptConfig.cmake)  # NLopt::nlopt_cxx
find_package(GSL REQUIRED)              # CMake's FindGSL: GSL::gsl
find_package(SQLite3 REQUIRED)          # CMake's FindSQLite3: SQLite::SQLite3
find_package(nlohmann_json 3 REQUIRED)  # nlohmann_json::nlohmann_json
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)  # PkgConfig::HTTPLIB

add_subdirectory(core)
# Virtual test rigs (angle of repose, direct shear) are part of soilcal_core; their sources are
# listed in core/rigs/CMakeLists.txt, which adds them to that target.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/core/rigs/CMakeLists.txt)
  add_subdirectory(core/rigs)
endif()
add_subdirectory(doe)
add_subdirectory(store)
add_subdirectory(service)

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
