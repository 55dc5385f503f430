# One benchmark executable per bench/*_bench.cpp (plain main programs printing their figures).
file(GLOB SMEAR_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${SMEAR_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE smear_cli_support smear_warnings)
endforeach()
