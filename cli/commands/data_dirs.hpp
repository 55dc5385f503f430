// Data directories compiled into the `smear` executable (cli/CMakeLists.txt): the installed
// share/smear and the source tree's data/. Used for the default calibration and case presets.
#pragma once

#ifndef SMEAR_INSTALL_DATA_DIR
#define SMEAR_INSTALL_DATA_DIR ""
#endif
#ifndef SMEAR_SOURCE_DATA_DIR
#define SMEAR_SOURCE_DATA_DIR ""
#endif

namespace smear::cli {
inline constexpr const char* kInstalledDataDir = SMEAR_INSTALL_DATA_DIR;
inline constexpr const char* kSourceDataDir = SMEAR_SOURCE_DATA_DIR;
}  // namespace smear::cli
