# mmmesh: the command-line front end of the pipeline.
find_package(ZLIB REQUIRED) # mmNiftiCheck.h reads NIfTI headers (.nii and .nii.gz)
add_executable(mmmesh mmmesh.cxx mmNiftiCheck.h)
target_link_libraries(mmmesh PRIVATE MultiMaterial::Filters ZLIB::ZLIB
  VTK::CommonCore VTK::CommonDataModel VTK::IOImage VTK::IOXML VTK::IOGeometry VTK::IOPLY)
target_compile_options(mmmesh PRIVATE ${MM_WARNINGS})
install(TARGETS mmmesh RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
