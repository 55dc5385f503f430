# A fault-seal program that needs smear's analytic library alone: find_package(smear
# COMPONENTS analytic) must configure without NLopt and OpenMP (run_consumer.cmake
# configures it with both disabled), and link smear::analytic only.
cmake_minimum_required(VERSION 3.20)
project(smear_analytic_consumer LANGUAGES CXX)
find_package(smear REQUIRED COMPONENTS analytic)
add_executable(smear_analytic_consumer main.cpp)
target_link_libraries(smear_analytic_consumer PRIVATE smear::analytic)
# only the component asked for is defined: smear::calibrate used to be defined too and failed
# at generate time for want of NLopt::nlopt (library-consumer review)
if(TARGET smear::sdem OR TARGET smear::calibrate)
  message(FATAL_ERROR "find_package(smear COMPONENTS analytic) defined smear::sdem or smear::calibrate")
endif()
