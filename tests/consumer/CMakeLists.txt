# A library user's project: find the installed smear package and link its libraries.
# Built and run by the CTest test `installed_package_consumer` (tests/CMakeLists.txt).
cmake_minimum_required(VERSION 3.20)
project(smear_consumer LANGUAGES CXX)
find_package(smear REQUIRED COMPONENTS calibrate)   # brings smear::analytic, which it needs
if(NOT TARGET smear::analytic OR TARGET smear::sdem)
  message(FATAL_ERROR "COMPONENTS calibrate: expected smear::analytic and no smear::sdem")
endif()
find_package(smear REQUIRED COMPONENTS analytic sdem calibrate)   # a second call adds sdem
add_executable(smear_consumer main.cpp)
target_link_libraries(smear_consumer PRIVATE smear::analytic smear::sdem smear::calibrate)
# the shipped data, found through the package (smear_DATA_DIR)
target_compile_definitions(smear_consumer PRIVATE SMEAR_DATA_DIR="${smear_DATA_DIR}")
# a component the package does not have is reported as not found
find_package(smear QUIET COMPONENTS no_such_component)
if(smear_FOUND)
  message(FATAL_ERROR "find_package(smear COMPONENTS no_such_component) was found")
endif()
if(NOT smear_NOT_FOUND_MESSAGE MATCHES "no_such_component")
  message(FATAL_ERROR "the not-found message does not name the component: ${smear_NOT_FOUND_MESSAGE}")
endif()
