file(GLOB SMEAR_CALIBRATE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
smear_add_library(calibrate SOURCES ${SMEAR_CALIBRATE_SOURCES}
  PUBLIC_DEPS smear::analytic PRIVATE_DEPS NLopt::nlopt GSL::gsl
  $<BUILD_INTERFACE:Eigen3::Eigen>)  # header-only and private: installed users need no Eigen
