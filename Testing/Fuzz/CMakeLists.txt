# libFuzzer targets (clang only; built and run by scripts/fuzz-libfuzzer.sh, not part of ctest).
# The whole tree is compiled with -fsanitize=fuzzer-no-link,address by the script; only the
# fuzz executables link the fuzzer main.
add_executable(mmFuzzRead mmFuzzRead.cxx)
target_link_libraries(mmFuzzRead PRIVATE MultiMaterial::Filters
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::IOImage VTK::IOXML)
target_compile_options(mmFuzzRead PRIVATE -fsanitize=fuzzer)
target_link_options(mmFuzzRead PRIVATE -fsanitize=fuzzer)
