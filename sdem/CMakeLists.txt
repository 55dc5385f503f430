file(GLOB SMEAR_SDEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
smear_add_library(sdem SOURCES ${SMEAR_SDEM_SOURCES} PRIVATE_DEPS OpenMP::OpenMP_CXX
  $<BUILD_INTERFACE:Eigen3::Eigen>)  # header-only and private: installed users need no Eigen
target_compile_options(smear_sdem PRIVATE $<$<CONFIG:Release>:-O3>)
