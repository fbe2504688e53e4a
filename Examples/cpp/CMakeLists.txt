# A C++ VTK application using the installed MultiMaterialMeshing package.
#   cmake -S Examples/cpp -B build-example -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.16)
project(MultiMaterialExample LANGUAGES C CXX)
find_package(MultiMaterialMeshing REQUIRED)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
add_executable(mm_example mm_example.cxx)
target_link_libraries(mm_example PRIVATE MultiMaterial::Filters VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
