# Python, ParaView and packaging tests (ctest).
set(_py_dir "${CMAKE_CURRENT_SOURCE_DIR}")
set(_pypath "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/python3/dist-packages")
if(MM_BUILD_PYTHON)
  add_test(NAME Python.Wrapping
    COMMAND /usr/bin/python3 "${_py_dir}/TestWrapping.py")
  set_tests_properties(Python.Wrapping PROPERTIES ENVIRONMENT "PYTHONPATH=${_pypath}")
endif()
if(MM_BUILD_PLUGIN)
  find_program(MM_PVPYTHON pvpython)
  set(_plugin_dir "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/paraview-5.11/plugins/MultiMaterialMeshing")
  if(MM_PVPYTHON)
    add_test(NAME ParaView.Plugin
      COMMAND "${MM_PVPYTHON}" "${_py_dir}/TestPlugin.py" "${_plugin_dir}/MultiMaterialMeshing.so")
    set_tests_properties(ParaView.Plugin PROPERTIES ENVIRONMENT "PYTHONPATH=${_pypath}")
  endif()
  add_test(NAME ParaView.GUI
    COMMAND "${_py_dir}/TestGUI.sh" "${_plugin_dir}" "${CMAKE_BINARY_DIR}/Testing/paraview-gui.png" "${_pypath}")
  set_tests_properties(ParaView.GUI PROPERTIES TIMEOUT 400 RUN_SERIAL ON SKIP_RETURN_CODE 77)
endif()
add_test(NAME Install.Example
  COMMAND "${_py_dir}/TestInstall.sh" "${CMAKE_BINARY_DIR}" "${CMAKE_SOURCE_DIR}")
set_tests_properties(Install.Example PROPERTIES TIMEOUT 600)
add_test(NAME CLI.Usage COMMAND "${_py_dir}/TestCLI.sh" "$<TARGET_FILE:mmmesh>")
add_test(NAME CLI.BadInput COMMAND "${_py_dir}/TestBadInputCLI.sh" "$<TARGET_FILE:mmmesh>")
add_test(NAME CLI.LabelTables
  COMMAND "${_py_dir}/TestLabelTablesCLI.sh" "$<TARGET_FILE:mmmesh>" "${MM_ATLAS_DIR}")
add_test(NAME CLI.FullDisk COMMAND "${_py_dir}/TestFullDiskCLI.sh" "$<TARGET_FILE:mmmesh>")
if(MM_BUILD_PYTHON)
  # The whole complex to tetgen and gmsh, run as programs (issue 17 item 3).
  add_test(NAME CLI.SolverExport COMMAND /usr/bin/python3 "${_py_dir}/TestSolverExport.py"
    "$<TARGET_FILE:mmmesh>" "$<TARGET_FILE:mmphantom>")
  set_tests_properties(CLI.SolverExport PROPERTIES ENVIRONMENT "MM_PYTHONPATH=${_pypath}"
    SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
set_tests_properties(CLI.FullDisk PROPERTIES SKIP_RETURN_CODE 77)
if(MM_BUILD_PLUGIN)
  # Under MPI (issue 18 item 1): 2 ranks give together what 1 rank gives. Skipped (77) without
  # mpirun or pvbatch.
  find_program(MM_MPIRUN NAMES mpirun mpiexec)
  find_program(MM_PVBATCH pvbatch)
  add_test(NAME ParaView.MPI
    COMMAND "${_py_dir}/TestMPI.sh" "${MM_MPIRUN}" "${MM_PVBATCH}" "${_plugin_dir}/MultiMaterialMeshing.so")
  set_tests_properties(ParaView.MPI PROPERTIES ENVIRONMENT "PYTHONPATH=${_pypath}"
    TIMEOUT 300 RUN_SERIAL ON SKIP_RETURN_CODE 77)
endif()
