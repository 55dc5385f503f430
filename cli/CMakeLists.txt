# Support library: JSON input validation, atomic writers, the figure library's loader.
# Position-independent, since the figure library links it too.
file(GLOB SMEAR_CLI_SUPPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(smear_cli_support STATIC ${SMEAR_CLI_SUPPORT_SOURCES})
set_target_properties(smear_cli_support PROPERTIES POSITION_INDEPENDENT_CODE ON)
# GCC 12 warns -Wrestrict on "literal" + std::string&& in position-independent code, a known
# false positive (GCC bug 105329); the CLI code builds strings that way throughout.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(smear_cli_support PUBLIC -Wno-restrict)
endif()
target_include_directories(smear_cli_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(smear_cli_support PUBLIC nlohmann_json::nlohmann_json CLI11::CLI11
  smear::analytic smear::sdem smear::calibrate ${CMAKE_DL_LIBS} PRIVATE smear_warnings)
# Where an installed smear finds the figure library, relative to its executable.
file(RELATIVE_PATH SMEAR_FIGURES_RELATIVE_DIR ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_LIBDIR}/smear)
target_compile_definitions(smear_cli_support PRIVATE
  SMEAR_FIGURES_RELATIVE_DIR="${SMEAR_FIGURES_RELATIVE_DIR}"
  SMEAR_FIGURES_INSTALL_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/smear")
# One id per configured build tree, compiled into the loader and the library (only those two
# files): the executable refuses a figure library of another build.
if(NOT DEFINED CACHE{SMEAR_FIGURES_BUILD_ID})
  string(RANDOM LENGTH 16 ALPHABET 0123456789abcdef smear_figures_random)
  set(SMEAR_FIGURES_BUILD_ID "${PROJECT_VERSION}-${smear_figures_random}" CACHE INTERNAL
      "build id shared by smear and libsmear_figures.so")
endif()
set_source_files_properties(support/figure_loader.cpp figures/figure_library_export.cpp
  PROPERTIES COMPILE_DEFINITIONS "SMEAR_FIGURES_BUILD_ID=\"${SMEAR_FIGURES_BUILD_ID}\"")

# The Cairo figures, a shared library the executable loads on its first figure
# (figures/figure_library.hpp): Cairo and its font and X11 libraries are not mapped by runs
# that draw nothing. Built next to the executable, installed under <libdir>/smear.
file(GLOB SMEAR_FIGURE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/figures/*.cpp)
add_library(smear_figures SHARED ${SMEAR_FIGURE_SOURCES})
target_link_libraries(smear_figures PUBLIC smear_cli_support PkgConfig::CAIRO PRIVATE smear_warnings)
set_target_properties(smear_figures PROPERTIES OUTPUT_NAME smear_figures
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
if(BUILD_SHARED_LIBS)  # installed in <libdir>/smear, it finds libsmear_*.so one up
  set_target_properties(smear_figures PROPERTIES INSTALL_RPATH "$ORIGIN/..")
endif()
install(TARGETS smear_figures LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/smear)

# The executable: one file per sub-command under commands/, registered statically.
file(GLOB SMEAR_CLI_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
add_executable(smear main.cpp ${SMEAR_CLI_COMMAND_SOURCES})
target_compile_definitions(smear PRIVATE SMEAR_VERSION="${PROJECT_VERSION}")
# Default calibration lookup of `smear predict` (docs/calibration.md, the calibration file): installed data dir, then source tree.
target_compile_definitions(smear PRIVATE
  SMEAR_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/smear"
  SMEAR_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_link_libraries(smear PRIVATE smear_cli_support smear_warnings)
# The figure library's calls into the support code (the registry of temporaries a stop
# signal removes) resolve to the executable's own copy, so there is one registry.
set_target_properties(smear PROPERTIES ENABLE_EXPORTS ON)
# With -DBUILD_SHARED_LIBS=ON the installed executable finds libsmear_*.so in <libdir>: it had
# no RUNPATH and would not start (library-consumer review).
# Static builds get no RUNPATH (nothing to find; Debian's lintian flags a custom one).
if(BUILD_SHARED_LIBS)
  file(RELATIVE_PATH SMEAR_LIB_RELATIVE_DIR ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
  set_target_properties(smear PROPERTIES INSTALL_RPATH "$ORIGIN/${SMEAR_LIB_RELATIVE_DIR}")
endif()
add_dependencies(smear smear_figures)
install(TARGETS smear RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
