// figure_library(): loads libsmear_figures.so on the first figure (figures/figure_library.hpp).
#include <dlfcn.h>

#include <cstring>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "figures/canvas.hpp"
#include "figures/figure_library.hpp"
#include "support/json_input.hpp"

#ifndef SMEAR_FIGURES_LIBRARY_NAME
#define SMEAR_FIGURES_LIBRARY_NAME "libsmear_figures.so"
#endif
#ifndef SMEAR_FIGURES_RELATIVE_DIR
#define SMEAR_FIGURES_RELATIVE_DIR "../lib/smear"
#endif
#ifndef SMEAR_FIGURES_INSTALL_DIR
#define SMEAR_FIGURES_INSTALL_DIR ""
#endif

namespace smear::cli::figures {

bool figure_format_supported(const std::string& path) {
  const std::string ext = figure_format_of(path);
  return ext == ".png" || ext == ".svg" || ext == ".pdf";
}

void check_figure_output(const std::string& option, const std::string& path) {
  if (!figure_format_supported(path))
    throw InputError(option + " " + path + ": unsupported figure format (use .png, .svg or .pdf)");
  figure_library();
}

namespace {

const FigureLibrary* load_figure_library() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe_dir = fs::read_symlink("/proc/self/exe", ec).parent_path();
  std::vector<fs::path> tried;
  if (!ec) {
    tried.push_back(exe_dir / SMEAR_FIGURES_LIBRARY_NAME);
    tried.push_back((exe_dir / SMEAR_FIGURES_RELATIVE_DIR / SMEAR_FIGURES_LIBRARY_NAME).lexically_normal());
  }
  if (*SMEAR_FIGURES_INSTALL_DIR)
    tried.push_back(fs::path(SMEAR_FIGURES_INSTALL_DIR) / SMEAR_FIGURES_LIBRARY_NAME);
  std::string why;
  for (const auto& p : tried) {
    if (!fs::exists(p, ec)) {
      why += "\n  " + p.string() + ": not there";
      continue;
    }
    void* handle = ::dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      const char* e = ::dlerror();
      why += "\n  " + p.string() + ": " + (e ? e : "cannot be loaded");
      continue;
    }
    using Entry = const FigureLibrary* (*)();
    auto entry = reinterpret_cast<Entry>(::dlsym(handle, "smear_figure_library_v2"));
    if (entry == nullptr) {
      why += "\n  " + p.string() + ": has no smear_figure_library_v2 (another version of smear?)";
      ::dlclose(handle);
      continue;
    }
    const FigureLibrary* library = entry();
    if (library == nullptr || std::strcmp(library->build_id, SMEAR_FIGURES_BUILD_ID) != 0) {
      why += "\n  " + p.string() + ": from another build of smear (build " +
             (library ? library->build_id : "?") + ", this executable's " SMEAR_FIGURES_BUILD_ID ")";
      ::dlclose(handle);
      continue;
    }
    return library;  // the library stays loaded for the rest of the process
  }
  // an installation problem, not a fault of smear's: an error (exit 1) that says what to do
  // (it read "internal error"; new-user review, a copied executable)
  throw OutputError("cannot load the figure library " SMEAR_FIGURES_LIBRARY_NAME
                    ", which draws smear's figures: it must lie beside the smear executable (as in "
                    "the build tree's cli/) or in the installed lib/smear/; copy or install both "
                    "(cmake --install), or leave the figure options out; tried:" + why);
}

}  // namespace

const FigureLibrary& figure_library() {
  static std::once_flag once;
  static const FigureLibrary* library = nullptr;
  std::call_once(once, [] { library = load_figure_library(); });
  return *library;
}

}  // namespace smear::cli::figures
