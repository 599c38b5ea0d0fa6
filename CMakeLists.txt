cmake_minimum_required(VERSION 3.16)
project(auvgrav VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Strap-down gravimetry for autonomous underwater vehicles")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(AUVGRAV_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(AUVGRAV_FUZZ "Build the tests/fuzz harnesses as libFuzzer programs (clang; ctest label fuzz fuzzes)" OFF)
option(AUVGRAV_WERROR "Treat compiler warnings as errors" ON)
include(CTest)   # defines BUILD_TESTING

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(AuvgravHelpers)

# --- third-party, all from Debian 12 (tools/install-deps.sh) ---
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(GeographicLib CONFIG QUIET)   # upstream config; Debian 12 ships only a .pc file
set(AUVGRAV_GEOGRAPHICLIB_PKGCONFIG OFF)      # (for auvgrav-config.cmake: how consumers find it)
if(NOT TARGET GeographicLib::GeographicLib)
  set(AUVGRAV_GEOGRAPHICLIB_PKGCONFIG ON)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(GEOGRAPHICLIB REQUIRED IMPORTED_TARGET GLOBAL geographiclib>=2.0)
  add_library(GeographicLib::GeographicLib ALIAS PkgConfig::GEOGRAPHICLIB)
endif()
find_package(Ceres 2.1 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(netCDF REQUIRED CONFIG)   # netcdf-c (libnetcdf-dev): anomaly.nc (io/formats/netcdf_track.hpp)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)   # libssl-dev: SHA-256 of the RIHS01 type hashes in recordings
find_package(fmt REQUIRED)   # libfmt-dev: Dragonbox shortest doubles for the CSV writers (io/formats/csv.hpp)

# --- modules, in dependency order (each depends only on those above it) ---
add_subdirectory(models)     # pure physics: Eigen, GeographicLib
add_subdirectory(thermal)    # thermal error model (+ Ceres fits)
add_subdirectory(drift)      # drift error model (+ Ceres fits)
add_subdirectory(tumble)     # multi-position (tumble) calibration of the triax (+ Ceres fit)
add_subdirectory(engine)     # streaming pipeline
add_subdirectory(scenarios)  # synthetic-mission simulator (uses models only)
add_subdirectory(crossovers) # crossover detection + line adjustment (Eigen only)
add_subdirectory(io)         # formats, Fast DDS, command line (the auvgrav executable)
add_subdirectory(examples)   # embedding the onboard engine (io::OnboardNode), built and run by ctest

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

# The CMake package (find_package(auvgrav); tests/package builds a consumer against an installed copy).
include(CMakePackageConfigHelpers)
install(EXPORT auvgravTargets NAMESPACE auvgrav:: FILE auvgrav-targets.cmake DESTINATION lib/cmake/auvgrav)
configure_package_config_file(cmake/auvgrav-config.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/auvgrav-config.cmake
                              INSTALL_DESTINATION lib/cmake/auvgrav)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/auvgrav-config-version.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/auvgrav-config.cmake ${CMAKE_CURRENT_BINARY_DIR}/auvgrav-config-version.cmake
        DESTINATION lib/cmake/auvgrav)
