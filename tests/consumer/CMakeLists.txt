# A library user's project: find the installed smear package and link smear::analytic.
# Built and run by the CTest test `installed_package_consumer` (tests/CMakeLists.txt).
cmake_minimum_required(VERSION 3.20)
project(smear_consumer LANGUAGES CXX)
find_package(smear REQUIRED)
add_executable(smear_consumer main.cpp)
target_link_libraries(smear_consumer PRIVATE smear::analytic)
