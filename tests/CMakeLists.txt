# One GoogleTest executable per tests/*_test.cpp, discovered into CTest.
include(GoogleTest)
file(GLOB SMEAR_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${SMEAR_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE smear_cli_support GTest::gtest_main smear_warnings)
  target_compile_definitions(${name} PRIVATE
    SMEAR_EXE="$<TARGET_FILE:smear>"
    SMEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SMEAR_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_dependencies(${name} smear)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endforeach()
