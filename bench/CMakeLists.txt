# Benchmark helpers (not tests): the peer pipelines built from this VTK, and an upsampler.
add_executable(mmpeers mmpeers.cxx)
target_link_libraries(mmpeers PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOImage
  VTK::IOXML VTK::FiltersCore VTK::FiltersGeneral)
target_compile_options(mmpeers PRIVATE ${MM_WARNINGS})
add_executable(mmupsample mmupsample.cxx)
target_link_libraries(mmupsample PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOImage VTK::IOXML)
target_compile_options(mmupsample PRIVATE ${MM_WARNINGS})
