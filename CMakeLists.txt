cmake_minimum_required(VERSION 3.20)
project(smear VERSION 0.1.0 DESCRIPTION "Clay smear prediction along faults" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SMEAR_BUILD_CLI "Build the smear command-line tool" ON)
option(SMEAR_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SMEAR_BUILD_BENCH "Build the benchmarks under bench/" ON)
option(SMEAR_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(cmake/SmearLibrary.cmake)

# Every dependency comes from Debian's packages through find_package.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)   # header-only, private to sdem and calibrate
find_package(GSL REQUIRED)
find_package(NLopt CONFIG REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
if(SMEAR_BUILD_CLI OR SMEAR_BUILD_TESTS OR SMEAR_BUILD_FUZZ)
  find_package(nlohmann_json 3.10 REQUIRED)
  find_package(CLI11 CONFIG REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
endif()

# Warnings for our own targets only.
add_library(smear_warnings INTERFACE)
target_compile_options(smear_warnings INTERFACE -Wall -Wextra -Wpedantic)

add_subdirectory(analytic)
add_subdirectory(sdem)
add_subdirectory(calibrate)
if(SMEAR_BUILD_CLI OR SMEAR_BUILD_TESTS OR SMEAR_BUILD_FUZZ)
  add_subdirectory(cli)
endif()
if(SMEAR_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(SMEAR_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SMEAR_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Installable package: find_package(smear) gives smear::analytic, smear::sdem, smear::calibrate
# (one export set each, installed by smear_add_library; cmake/smearConfig.cmake.in).
# The shipped data, with the libraries or without the CLI: the default calibration, the
# examples and the sandbox presets (the package config points smear_DATA_DIR at it).
set(SMEAR_INSTALL_DATA_DIR ${CMAKE_INSTALL_DATADIR}/smear)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/examples ${PROJECT_SOURCE_DIR}/data/calibration
                  ${PROJECT_SOURCE_DIR}/data/cases
        DESTINATION ${SMEAR_INSTALL_DATA_DIR})
# The documentation the headers point to (docs/models.md, docs/design/SDEM.md, ...), with
# the README, under <prefix>/share/doc/smear/.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
# the package config asks for NLopt and OpenMP (private dependencies) only of static libraries
if(BUILD_SHARED_LIBS)
  set(SMEAR_STATIC_LIBRARIES FALSE)
else()
  set(SMEAR_STATIC_LIBRARIES TRUE)
endif()
configure_package_config_file(cmake/smearConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/smearConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/smear
  PATH_VARS SMEAR_INSTALL_DATA_DIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/smearConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)   # before 1.0 a minor release may change the API
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/smearConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/smearConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/smear)
