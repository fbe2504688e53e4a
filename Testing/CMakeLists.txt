# GoogleTest suites (one executable per topic) and the mmphantom smoke test.
# Each gtest case is its own ctest test (gtest_discover_tests). MM_FUZZ_COUNT in the environment
# sets the number of random volumes of the property tests.
find_package(GTest REQUIRED)
include(GoogleTest)

# Optional real data (Debian package mricron-data); the tests skip when a file is absent.
set(MM_ATLAS_DIR "/usr/share/mricron/templates" CACHE PATH "Folder holding brodmann.nii.gz and aal.nii.gz")

# mm_add_gtest(Name [gtest filter]): Cxx/Name.cxx, one ctest test per gtest case.
function(mm_add_gtest name)
  set(filter "*")
  if(ARGC GREATER 1)
    set(filter "${ARGV1}")
  endif()
  add_executable(${name} Cxx/${name}.cxx Cxx/mmMeshChecker.h Cxx/mmTestHelpers.h Cxx/mmSnapshot.h)
  target_link_libraries(${name} PRIVATE GTest::gtest_main MultiMaterial::Filters mmPhantoms
    VTK::IOXML VTK::IOImage VTK::CommonDataModel VTK::CommonCore)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/Cxx")
  target_compile_definitions(${name} PRIVATE "MM_ATLAS_DIR=\"${MM_ATLAS_DIR}\"")
  target_compile_options(${name} PRIVATE ${MM_WARNINGS})
  gtest_discover_tests(${name}
    TEST_PREFIX "${name}."
    TEST_FILTER "${filter}"
    DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 300 LABELS "${name}")
endfunction()

# mm_add_kernel_gtest(Name): a kernel unit test, linked with the kernel library alone (no VTK).
function(mm_add_kernel_gtest name)
  add_executable(${name} Cxx/${name}.cxx Cxx/mmMeshChecker.h Cxx/mmVoxelTestHelpers.h)
  target_link_libraries(${name} PRIVATE GTest::gtest_main mmKernels mmPhantoms)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/Cxx")
  target_compile_options(${name} PRIVATE ${MM_WARNINGS})
  gtest_discover_tests(${name}
    TEST_PREFIX "${name}."
    DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 300 LABELS "${name}")
endfunction()

mm_add_gtest(TestPhantoms "-PhantomFile.*") # PhantomFile: run by mmphantom.read below
mm_add_kernel_gtest(TestVoxelCures)
mm_add_gtest(TestCureFilters)
mm_add_gtest(TestPartition)
mm_add_gtest(TestFlow)
mm_add_gtest(TestRemesh)
mm_add_gtest(TestBadInput)
mm_add_gtest(TestChainFuzz)
mm_add_gtest(TestDeterminism)
mm_add_kernel_gtest(TestMeshChecks)
mm_add_kernel_gtest(TestImplicitFairing)
mm_add_kernel_gtest(TestFlowEndPhase)
mm_add_kernel_gtest(TestParallel)
mm_add_gtest(TestIO)
mm_add_gtest(TestMultiMaterialMesh)
mm_add_gtest(TestPieces)
mm_add_gtest(TestLabelTable)
target_link_libraries(TestLabelTable PRIVATE VTK::IOGeometry VTK::IOPLY) # reads OBJ and PLY back
target_link_libraries(TestIO PRIVATE VTK::jsoncpp) # parses the --stats JSON back

# mmphantom writes a .vti that TestPhantoms reads back (fixture: the writer runs first).
set(mm_phantom_vti "${CMAKE_CURRENT_BINARY_DIR}/mmphantom-capsid72-24.vti")
add_test(NAME mmphantom.write COMMAND mmphantom capsid72 "${mm_phantom_vti}" 24)
set_tests_properties(mmphantom.write PROPERTIES FIXTURES_SETUP mm_phantom_vti)
add_test(NAME mmphantom.unknown COMMAND mmphantom no-such-phantom "${CMAKE_CURRENT_BINARY_DIR}/x.vti")
set_tests_properties(mmphantom.unknown PROPERTIES WILL_FAIL TRUE)
add_test(NAME mmphantom.read COMMAND TestPhantoms --gtest_filter=PhantomFile.*)
set_tests_properties(mmphantom.read PROPERTIES FIXTURES_REQUIRED mm_phantom_vti
  ENVIRONMENT "MM_PHANTOM_VTI=${mm_phantom_vti}")
