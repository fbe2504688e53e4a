# Body of the MultiMaterial::Filters module. Not add_subdirectory()'d: the top-level
# CMakeLists.txt copies the root vtk.module into the build tree beside a CMakeLists.txt that
# include()s this file, so paths here are absolute.
set(_mm_dir "${CMAKE_CURRENT_LIST_DIR}")
set(classes
  vtkTinyRegionCure
  vtkNonManifoldCure
  vtkMultiMaterialPartition
  vtkConstrainedGeometricFlow
  vtkMultiMaterialRemesh
  vtkMultiMaterialMeshQuality
  vtkMultiMaterialMesh
  vtkMultiMaterialComplexWriter
  vtkMultiMaterialLabelReader)
set(mm_classes)
foreach(c IN LISTS classes)
  list(APPEND mm_classes "${_mm_dir}/${c}")
endforeach()
# The kernels: plain C++ without VTK, a static library of their own (their unit tests link it
# alone); the module links it whole, so every kernel function is in the module's library too.
add_library(mmKernels STATIC
  "${_mm_dir}/Kernels/mmVoxelCures.cxx"
  "${_mm_dir}/Kernels/mmInterfaceComplex.cxx"
  "${_mm_dir}/Kernels/mmGeometricFlow.cxx"
  "${_mm_dir}/Kernels/mmFlowClassify.cxx"
  "${_mm_dir}/Kernels/mmFlowStepControl.cxx"
  "${_mm_dir}/Kernels/mmFlowFlips.cxx"
  "${_mm_dir}/Kernels/mmFlowVolume.cxx"
  "${_mm_dir}/Kernels/mmFlowIntersections.cxx"
  "${_mm_dir}/Kernels/mmFlowParts.h"
  "${_mm_dir}/Kernels/mmImplicitFairing.cxx"
  "${_mm_dir}/Kernels/mmMeshChecks.cxx"
  "${_mm_dir}/Kernels/mmRemesh.cxx"
  "${_mm_dir}/Kernels/mmParallel.cxx")
find_package(Threads REQUIRED) # mmParallel: std::thread
target_link_libraries(mmKernels PUBLIC Threads::Threads)
target_include_directories(mmKernels PUBLIC "${_mm_dir}") # "Kernels/mmX.h"
target_compile_features(mmKernels PUBLIC cxx_std_17)
target_compile_options(mmKernels PRIVATE ${MM_WARNINGS})
set_target_properties(mmKernels PROPERTIES POSITION_INDEPENDENT_CODE ON)
set(mm_module_sources
  "${_mm_dir}/mmVTKLabels.cxx"
  "${_mm_dir}/mmVTKComplex.cxx"
  "${_mm_dir}/mmVTKStatistics.cxx"
  "${_mm_dir}/mmVTKFilter.cxx"
  "${_mm_dir}/mmIO.cxx"
  "${_mm_dir}/mmLabelTable.cxx"
  "${_mm_dir}/mmOutputFiles.cxx"
  "${_mm_dir}/mmSolverExport.cxx"
  "${_mm_dir}/mmNiftiCheck.cxx"
  "${_mm_dir}/mmRunReport.cxx")
set(mm_kernel_headers
  "${_mm_dir}/Kernels/mmGrid.h"
  "${_mm_dir}/Kernels/mmLabels.h"
  "${_mm_dir}/Kernels/mmVoxelCures.h"
  "${_mm_dir}/Kernels/mmInterfaceComplex.h"
  "${_mm_dir}/Kernels/mmGeometricFlow.h"
  "${_mm_dir}/Kernels/mmImplicitFairing.h"
  "${_mm_dir}/Kernels/mmMeshChecks.h"
  "${_mm_dir}/Kernels/mmRemesh.h"
  "${_mm_dir}/Kernels/mmParallel.h"
  "${_mm_dir}/Kernels/mmUnionFind.h")
vtk_module_add_module(MultiMaterial::Filters
  CLASSES ${mm_classes}
  SOURCES ${mm_module_sources}
  # Public, not wrapped: files in and out, the run report (mmmesh, the fuzz target, tests).
  NOWRAP_HEADERS
    "${_mm_dir}/mmIO.h"
    "${_mm_dir}/mmLabelTable.h"
    "${_mm_dir}/mmOutputFiles.h"
    "${_mm_dir}/mmSolverExport.h"
    "${_mm_dir}/mmNiftiCheck.h"
    "${_mm_dir}/mmRunReport.h"
  PRIVATE_HEADERS
    "${_mm_dir}/mmVTKLabels.h"
    "${_mm_dir}/mmVTKComplex.h"
    "${_mm_dir}/mmVTKStatistics.h"
    "${_mm_dir}/mmVTKFilter.h")
# Kernel headers are public (plain C++, usable without a pipeline), installed under Kernels/.
install(FILES ${mm_kernel_headers}
  DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/MultiMaterialMeshing/Kernels")
vtk_module_include(MultiMaterial::Filters PUBLIC
  "$<BUILD_INTERFACE:${_mm_dir}>")
find_package(ZLIB REQUIRED) # mmNiftiCheck.cxx reads NIfTI headers (.nii and .nii.gz)
vtk_module_link(MultiMaterial::Filters PRIVATE ZLIB::ZLIB
  "$<LINK_LIBRARY:WHOLE_ARCHIVE,mmKernels>")
vtk_module_compile_options(MultiMaterial::Filters PRIVATE ${MM_WARNINGS})
