# Synthetic label volumes: a plain C++ library (no VTK) and the mmphantom writer (.vti).
add_library(mmPhantoms STATIC mmPhantoms.cxx mmPhantoms.h)
set_target_properties(mmPhantoms PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(mmPhantoms PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_features(mmPhantoms PUBLIC cxx_std_17)
target_compile_options(mmPhantoms PRIVATE ${MM_WARNINGS})

add_executable(mmphantom mmphantom.cxx)
target_link_libraries(mmphantom PRIVATE mmPhantoms VTK::IOXML VTK::CommonDataModel)
target_compile_options(mmphantom PRIVATE ${MM_WARNINGS})
