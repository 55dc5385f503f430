# libFuzzer targets (clang only). Built by scripts/fuzz.sh, which configures the whole tree
# with -fsanitize=fuzzer-no-link,address,undefined so the libraries are instrumented too.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SMEAR_BUILD_FUZZ needs clang (CMAKE_CXX_COMPILER=clang++)")
endif()
add_executable(model_input_fuzz model_input_fuzz.cpp)
target_link_libraries(model_input_fuzz PRIVATE smear_cli_support smear_warnings)
target_compile_options(model_input_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(model_input_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
