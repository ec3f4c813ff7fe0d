# The epb-dem suite: real liggghts-epb runs, serial and on 2 MPI ranks.
set(EPB_TEST_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with numpy/vtk (Debian's)")
set(EPB_TEST_ENV "EPB_EXE=$<TARGET_FILE:liggghts-epb>")

# name  script  ranks  timeout[s]
function(epb_test name script np timeout)
  add_test(NAME ${name} COMMAND ${EPB_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/${script} --np ${np})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${EPB_TEST_ENV}" TIMEOUT ${timeout}
                                          PROCESSORS ${np})
endfunction()

epb_test(slab_mapping_np1 test_slab_mapping.py 1 120)
epb_test(slab_mapping_np2 test_slab_mapping.py 2 120)
epb_test(fix_errors_np1 test_fix_errors.py 1 600)

# The fixes compile as plain sources of a LIGGGHTS src/ tree would.
add_test(NAME fixes_compile_in_tree
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target epb_intree_check)
set_tests_properties(fixes_compile_in_tree PROPERTIES TIMEOUT 600)

# liggghts-epb -h lists the project's styles beside the stock ones.
add_test(NAME help_lists_project_fixes COMMAND $<TARGET_FILE:liggghts-epb> -h)
set_tests_properties(help_lists_project_fixes PROPERTIES
  PASS_REGULAR_EXPRESSION "Fix styles added by epb-dem:.*slab2d.*timestep_guard.*Fix styles")
