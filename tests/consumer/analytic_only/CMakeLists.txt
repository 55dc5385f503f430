# A fault-seal program that needs smear's analytic library alone: find_package(smear
# COMPONENTS analytic) must configure without NLopt and OpenMP (run_consumer.cmake
# configures it with both disabled), and link smear::analytic only.
cmake_minimum_required(VERSION 3.20)
project(smear_analytic_consumer LANGUAGES CXX)
# calibrate is optional here: with NLopt out of reach it is left out, not a failure of the
# whole package (static libraries need NLopt; shared ones keep it private)
# An unknown optional component is only not found (it failed the whole package; library
# review); an unknown required one fails it, with the components' names in the message.
find_package(smear REQUIRED COMPONENTS analytic OPTIONAL_COMPONENTS calibrate geomodel)
if(smear_geomodel_FOUND OR NOT smear_FOUND)
  message(FATAL_ERROR "an unknown optional component: expected smear_geomodel_FOUND false, smear found")
endif()
get_target_property(_analytic_type smear::analytic TYPE)
if(_analytic_type STREQUAL "STATIC_LIBRARY" AND (smear_calibrate_FOUND OR TARGET smear::calibrate))
  message(FATAL_ERROR "optional calibrate without NLopt: expected smear_calibrate_FOUND false and no target")
endif()
add_executable(smear_analytic_consumer main.cpp)
target_link_libraries(smear_analytic_consumer PRIVATE smear::analytic)
# only the component asked for is defined: smear::calibrate used to be defined too and failed
# at generate time for want of NLopt::nlopt (library-consumer review)
if(TARGET smear::sdem)
  message(FATAL_ERROR "find_package(smear COMPONENTS analytic) defined smear::sdem")
endif()
