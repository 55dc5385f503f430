# One GoogleTest executable per tests/*_test.cpp, discovered into CTest.
include(GoogleTest)
file(GLOB SMEAR_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${SMEAR_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE smear_figures smear_cli_support GTest::gtest_main Eigen3::Eigen
    smear_warnings)  # Eigen: independent reference solutions
  set_target_properties(${name} PROPERTIES ENABLE_EXPORTS ON)  # as the smear executable (cli/)
  target_compile_definitions(${name} PRIVATE
    SMEAR_EXE="$<TARGET_FILE:smear>"
    SMEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SMEAR_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_dependencies(${name} smear)
  # ctest -j2 runs two tests at once on a 2-core machine: yielding OpenMP waits keep a
  # 2-thread test from spinning against its neighbour (results do not depend on it).
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 300 ENVIRONMENT "OMP_WAIT_POLICY=passive")
endforeach()

# Installed-package consumer: cmake --install into a temporary prefix, then build and run
# tests/consumer against it (find_package(smear), smear::analytic).
add_test(NAME installed_package_consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${PROJECT_BINARY_DIR}/consumer-test -DGENERATOR=${CMAKE_GENERATOR}
          -P ${PROJECT_SOURCE_DIR}/tests/consumer/run_consumer.cmake)
set_tests_properties(installed_package_consumer PROPERTIES TIMEOUT 300)
