# mmmesh: the command-line front end of the pipeline (argument parsing; the rest is the library).
add_executable(mmmesh mmmesh.cxx)
target_link_libraries(mmmesh PRIVATE MultiMaterial::Filters VTK::CommonCore VTK::CommonDataModel
  VTK::CommonExecutionModel)
target_compile_options(mmmesh PRIVATE ${MM_WARNINGS})
install(TARGETS mmmesh RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
