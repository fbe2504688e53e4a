# libFuzzer targets (clang only; built and run by scripts/fuzz-libfuzzer.sh, not part of ctest).
# The whole tree is compiled with -fsanitize=fuzzer-no-link,address by the script; only the
# fuzz executables link the fuzzer main.
find_package(ZLIB REQUIRED)
add_executable(mmFuzzRead mmFuzzRead.cxx)
target_include_directories(mmFuzzRead PRIVATE "${PROJECT_SOURCE_DIR}/Apps") # mmNiftiCheck.h
target_link_libraries(mmFuzzRead PRIVATE MultiMaterial::Filters ZLIB::ZLIB
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::IOImage VTK::IOXML)
target_compile_options(mmFuzzRead PRIVATE -fsanitize=fuzzer)
target_link_options(mmFuzzRead PRIVATE -fsanitize=fuzzer)
