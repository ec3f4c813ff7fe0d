# The epb-dem suite: real liggghts-epb runs, serial and on 2 MPI ranks.
set(EPB_TEST_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with numpy/vtk (Debian's)")
set(EPB_TEST_ENV "EPB_EXE=$<TARGET_FILE:liggghts-epb>")

# name  script  ranks  timeout[s]  [extra arguments]
function(epb_test name script np timeout)
  add_test(NAME ${name} COMMAND ${EPB_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/${script} --np ${np} ${ARGN})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${EPB_TEST_ENV}" TIMEOUT ${timeout}
                                          PROCESSORS ${np})
endfunction()

epb_test(slab_mapping_np1 test_slab_mapping.py 1 120)
epb_test(slab_mapping_np2 test_slab_mapping.py 2 120)
epb_test(fix_errors_np1 test_fix_errors.py 1 900)
epb_test(machine_meshes test_meshes.py 1 60)
epb_test(calibration_shear_np1 test_calibration.py 1 900 shear)
epb_test(calibration_shear_np2 test_calibration.py 2 900 shear)
epb_test(calibration_slump_np2 test_calibration.py 2 900 slump)
epb_test(zone_membership_np1 test_zone.py 1 300)
epb_test(zone_membership_np2 test_zone.py 2 300)

# The fixes compile as plain sources of a LIGGGHTS src/ tree would.
add_test(NAME fixes_compile_in_tree
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target epb_intree_check)
set_tests_properties(fixes_compile_in_tree PROPERTIES TIMEOUT 600)

# liggghts-epb -h lists the project's styles beside the stock ones.
add_test(NAME help_lists_project_fixes COMMAND $<TARGET_FILE:liggghts-epb> -h)
set_tests_properties(help_lists_project_fixes PROPERTIES
  PASS_REGULAR_EXPRESSION "Fix styles added by epb-dem:.*slab2d.*timestep_guard.*Fix styles")

# The tiny ground, made once; the tunnel tests read it.
set(EPB_TEST_GROUND ${CMAKE_BINARY_DIR}/test_ground)
epb_test(ground_tiny_np2 test_ground.py 2 900 --out ${EPB_TEST_GROUND})
set_tests_properties(ground_tiny_np2 PROPERTIES FIXTURES_SETUP tiny_ground)
foreach(mode_np invariants:1 invariants:2 ranks:1 restart:1 restart:2 pressure:1)
  string(REPLACE ":" ";" parts ${mode_np})
  list(GET parts 0 mode)
  list(GET parts 1 np)
  add_test(NAME tunnel_${mode}_np${np}
           COMMAND ${EPB_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_tunnel.py ${mode} --np ${np}
                   --ground ${EPB_TEST_GROUND})
  set_tests_properties(tunnel_${mode}_np${np} PROPERTIES ENVIRONMENT "${EPB_TEST_ENV}" TIMEOUT 900
                       FIXTURES_REQUIRED tiny_ground)
endforeach()
