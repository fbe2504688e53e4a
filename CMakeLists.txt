cmake_minimum_required(VERSION 3.16)
# C is needed: ParaView's CMake package looks up MPI::MPI_C.
project(MultiMaterialMeshing VERSION 0.1.0 LANGUAGES C CXX)

include(GNUInstallDirs) # before vtk_module_build, else CMAKE_DESTINATION errors

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# The ParaView plugin must be a shared library; VTK modules follow BUILD_SHARED_LIBS.
set(BUILD_SHARED_LIBS ON CACHE BOOL "Build shared libraries" FORCE)

find_program(MM_CCACHE ccache)
if(MM_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER "${MM_CCACHE}")
  set(CMAKE_CXX_COMPILER_LAUNCHER "${MM_CCACHE}")
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")

option(MM_BUILD_PLUGIN "Build the ParaView plugin (needs ParaView)" ON)
option(MM_BUILD_PYTHON "Wrap the module for Python as package 'multimaterial'" ON)
option(MM_BUILD_TESTING "Build the tests" ON)
option(MM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MM_BUILD_FUZZERS "Build the libFuzzer targets of Testing/Fuzz (clang; scripts/fuzz-libfuzzer.sh)" OFF)

# ParaView first, with explicit components (without them it needs Qt, GDAL, HDF5 ...).
find_package(ParaView 5.11 QUIET
  COMPONENTS RemotingCore RemotingServerManager RemotingClientServerStream ProcessXML WrapClientServer)
set(MM_VTK_COMPONENTS CommonCore CommonDataModel CommonExecutionModel CommonMath CommonSystem
  IOImage IOXML IOGeometry IOPLY IOLegacy FiltersCore FiltersGeneral jsoncpp)
if(MM_BUILD_PYTHON)
  list(APPEND MM_VTK_COMPONENTS Python WrappingPythonCore)
endif()
if(ParaView_FOUND)
  message(STATUS "MultiMaterialMeshing: building against ParaView ${ParaView_VERSION}")
  find_package(VTK REQUIRED COMPONENTS ${MM_VTK_COMPONENTS})
else()
  message(STATUS "MultiMaterialMeshing: ParaView not found, plugin off, plain VTK")
  set(MM_BUILD_PLUGIN OFF)
  find_package(VTK 9.1 REQUIRED COMPONENTS ${MM_VTK_COMPONENTS})
endif()

set(MM_WARNINGS -Wall -Wextra)
if(MM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# The module's vtk.module sits at the repository root. vtk_module_build add_subdirectory()s the
# folder that holds vtk.module, which cannot be the root itself: copy it into the build tree next
# to a one-line CMakeLists.txt that includes the module body (Filters/CMakeLists.txt).
set(MM_MODULE_DIR "${CMAKE_BINARY_DIR}/module")
configure_file("${CMAKE_SOURCE_DIR}/vtk.module" "${MM_MODULE_DIR}/vtk.module" COPYONLY)
file(WRITE "${MM_MODULE_DIR}/CMakeLists.txt.in"
  "include(\"${CMAKE_SOURCE_DIR}/Filters/CMakeLists.txt\")\n")
configure_file("${MM_MODULE_DIR}/CMakeLists.txt.in" "${MM_MODULE_DIR}/CMakeLists.txt" COPYONLY)

vtk_module_scan(
  MODULE_FILES "${MM_MODULE_DIR}/vtk.module"
  REQUEST_MODULES MultiMaterial::Filters
  PROVIDES_MODULES mm_modules
  ENABLE_TESTS OFF)
vtk_module_build(
  MODULES ${mm_modules}
  INSTALL_EXPORT MultiMaterialMeshingTargets
  PACKAGE MultiMaterialMeshing
  HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/MultiMaterialMeshing"
  CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/MultiMaterialMeshing"
  VERSION "${PROJECT_VERSION}"
  SOVERSION "1")

if(MM_BUILD_PYTHON)
  vtk_module_wrap_python(
    MODULES ${mm_modules}
    PYTHON_PACKAGE multimaterial
    MODULE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/MultiMaterialMeshing"
    INSTALL_HEADERS OFF
    TARGET MultiMaterial::PythonModules
    BUILD_STATIC OFF)
  set(MM_PY_DIR "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/multimaterial")
  file(WRITE "${MM_PY_DIR}/__init__.py"
    "\"\"\"MultiMaterialMeshing: quality partitioned meshing of label volumes (VTK filters).\n\n"
    "multimaterial.mesh(volume, ...) meshes a label volume in one call, multimaterial.read_labels(path)\n"
    "reads a volume and its label table; every filter class is here too (vtkMultiMaterialMesh, ...).\n"
    "\"\"\"\n"
    "from .MultiMaterialFilters import *  # noqa: F401,F403\n"
    "from .helpers import color_by_material, mesh, read_labels  # noqa: F401\n")
  configure_file("${CMAKE_SOURCE_DIR}/Filters/Python/helpers.py" "${MM_PY_DIR}/helpers.py" COPYONLY)
  install(FILES "${MM_PY_DIR}/__init__.py" "${MM_PY_DIR}/helpers.py"
    DESTINATION "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/multimaterial")
endif()

if(MM_BUILD_PLUGIN)
  # Plugin/paraview.plugin + Plugin/CMakeLists.txt (paraview_add_plugin naming the module).
  paraview_plugin_scan(
    PLUGIN_FILES "${CMAKE_SOURCE_DIR}/Plugin/paraview.plugin"
    PROVIDES_PLUGINS mm_plugins
    ENABLE_BY_DEFAULT ON)
  paraview_plugin_build(
    PLUGINS ${mm_plugins}
    LIBRARY_SUBDIRECTORY "paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/plugins"
    TARGET MultiMaterialMeshingPlugins
    INSTALL_EXPORT MultiMaterialMeshingPluginTargets
    CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/MultiMaterialMeshing")
endif()

add_subdirectory(Apps)
add_subdirectory(Data)
add_subdirectory(bench)

# Package config for consumers: find_package(MultiMaterialMeshing)
include(CMakePackageConfigHelpers)
configure_package_config_file(
  "${CMAKE_SOURCE_DIR}/cmake/MultiMaterialMeshingConfig.cmake.in"
  "${CMAKE_BINARY_DIR}/MultiMaterialMeshingConfig.cmake"
  INSTALL_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/MultiMaterialMeshing")
write_basic_package_version_file("${CMAKE_BINARY_DIR}/MultiMaterialMeshingConfigVersion.cmake"
  VERSION "${PROJECT_VERSION}" COMPATIBILITY SameMajorVersion)
install(FILES "${CMAKE_BINARY_DIR}/MultiMaterialMeshingConfig.cmake"
  "${CMAKE_BINARY_DIR}/MultiMaterialMeshingConfigVersion.cmake"
  DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/MultiMaterialMeshing")

if(MM_BUILD_FUZZERS)
  add_subdirectory(Testing/Fuzz)
endif()

if(MM_BUILD_TESTING)
  enable_testing()
  add_subdirectory(Testing)
  add_subdirectory(Testing/Python "${CMAKE_BINARY_DIR}/Testing/Python")
endif()
