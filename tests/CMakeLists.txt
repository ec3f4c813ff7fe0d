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
# split runs against the straight run, a centre within ytol, both contact paths
epb_test(slab_split_np1 test_slab_mapping.py 1 120 split)
epb_test(slab_split_np2 test_slab_mapping.py 2 120 split)
epb_test(local_damping_np1 test_local_damping.py 1 120)
epb_test(local_damping_np2 test_local_damping.py 2 120)
epb_test(sleep_block_np1 test_sleep.py 1 300 block)
epb_test(sleep_block_np2 test_sleep.py 2 300 block)
# particles created, the fix redefined, a sleeper outside the fix group
epb_test(sleep_events_np1 test_sleep.py 1 120 events)
epb_test(sleep_events_np2 test_sleep.py 2 120 events)
epb_test(fix_errors_np1 test_fix_errors.py 1 900)
epb_test(machine_meshes test_meshes.py 1 60)
# an error on one rank (MPI_Abort) keeps its ERROR line, output redirected
epb_test(abort_output_np1 test_fix_errors.py 1 120 abort)
epb_test(abort_output_np2 test_fix_errors.py 2 120 abort)
# fix rank_split cuts again after change_box
epb_test(rank_split_box_np2 test_fix_errors.py 2 120 resplit)
# unfix of fix tunnel_advance and its mesh in either order (also sanitized)
epb_test(unfix_order_np1 test_fix_errors.py 1 120 unfix)
epb_test(calibration_shear_np1 test_calibration.py 1 900 shear)
epb_test(calibration_shear_np2 test_calibration.py 2 900 shear)
epb_test(calibration_slump_np2 test_calibration.py 2 900 slump)
epb_test(zone_membership_np1 test_zone.py 1 300)
epb_test(zone_membership_np2 test_zone.py 2 300)

# The fast contact path (pair gran/disc2d) against the stock pair gran:
# identical outputs on the shear and slump decks (the tunnel's below).
epb_test(contact_path_shear_np1 test_contact_path.py 1 600 shear)
epb_test(contact_path_shear_np2 test_contact_path.py 2 600 shear)
epb_test(contact_path_slump_np1 test_contact_path.py 1 600 slump)
epb_test(contact_path_ground_walls_np1 test_contact_path.py 1 600 ground_walls)
epb_test(contact_path_ground_walls_np2 test_contact_path.py 2 600 ground_walls)
epb_test(contact_path_errors_np1 test_contact_path.py 1 300 errors)
epb_test(contact_path_errors_np2 test_contact_path.py 2 300 errors)

# Stability suite: closed elastic system, stiff springs, extremes.
epb_test(stability_energy_np1 test_stability.py 1 600 energy)
epb_test(stability_energy_np2 test_stability.py 2 600 energy)
epb_test(extreme_slump_np1 test_extreme.py 1 600 slump)

# The files doc/in_tree_build.md lists, copied alone into a LIGGGHTS-style
# src/ folder, compile there against the LIGGGHTS headers alone.
add_test(NAME fixes_compile_in_tree COMMAND ${EPB_INTREE_COMMAND})
set_tests_properties(fixes_compile_in_tree PROPERTIES TIMEOUT 600)

# ./epb: an unknown word named in one line on stderr, then the usage, exit 2.
add_test(NAME epb_script_usage COMMAND ${EPB_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_epb_script.py)
set_tests_properties(epb_script_usage PROPERTIES TIMEOUT 60)

# Tracked text (and .xz logs) free of the build machine's absolute paths
# and of talk of the project's working history (tests/test_tracked_text.py).
add_test(NAME tracked_text_clean COMMAND ${EPB_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_tracked_text.py)
set_tests_properties(tracked_text_clean PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)

# liggghts-epb -h lists the project's styles beside the stock ones.
add_test(NAME help_lists_project_fixes COMMAND $<TARGET_FILE:liggghts-epb> -h)
set_tests_properties(help_lists_project_fixes PROPERTIES
  PASS_REGULAR_EXPRESSION "Fix styles added by epb-dem:.*slab2d.*timestep_guard.*Fix styles")

# The tiny ground, made once; the tunnel tests read it.
set(EPB_TEST_GROUND ${CMAKE_BINARY_DIR}/test_ground)
epb_test(ground_tiny_np2 test_ground.py 2 900 --out ${EPB_TEST_GROUND})
set_tests_properties(ground_tiny_np2 PROPERTIES FIXTURES_SETUP tiny_ground)
# The deck's local-damping path (fix local_damping while the layers are made,
# off for the final settle), with a finer settle check and a faster plate so
# that it stays short; such a ground is looser (doc/ground.md).
epb_test(ground_tiny_damped_np2 test_ground.py 2 600 --out ${CMAKE_BINARY_DIR}/test_ground_damped
         --var local_damping=0.7 --var t_check=0.005 --var v_compact=0.5 --e-tol 0.02)
# script's modes on the tiny ground: one test per MODE:NP, named PREFIX_MODE_npNP
function(epb_ground_tests prefix script)
  foreach(mode_np ${ARGN})
    string(REPLACE ":" ";" parts ${mode_np})
    list(GET parts 0 mode)
    list(GET parts 1 np)
    add_test(NAME ${prefix}_${mode}_np${np}
             COMMAND ${EPB_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${mode} --np ${np}
                     --ground ${EPB_TEST_GROUND})
    set_tests_properties(${prefix}_${mode}_np${np} PROPERTIES ENVIRONMENT "${EPB_TEST_ENV}" TIMEOUT 900
                         PROCESSORS ${np} FIXTURES_REQUIRED tiny_ground)
  endforeach()
endfunction()
epb_ground_tests(tunnel test_tunnel.py invariants:1 invariants:2 epb:1 epb:2 ranks:1 split:2 restart:1 restart:2 restart_pressure:1
                 pressure:1 pressure:2 extend:1 extend:2 lining:1 lining:2 refusals:1)
epb_ground_tests(contact_path test_contact_path.py tunnel:1 tunnel:2 walls:1 machine:1 machine:2)
# what a researcher opens: the VTK series read by VTK and by ParaView itself
# (vtk_series_np1), tunnel_results.py's milestone refusal and plots
# (tunnel_results_np1)
epb_ground_tests(vtk test_post_outputs.py series:1)
epb_ground_tests(tunnel test_post_outputs.py results:1)
# a tiny ground straight and in two legs
epb_test(ground_legs_np1 test_ground.py 1 600 legs)
epb_test(ground_legs_np2 test_ground.py 2 600 legs)
epb_test(ground_plate_stress_np1 test_ground.py 1 300 plate_stress)
epb_test(ground_scenes_np1 test_ground.py 1 600 scenes)
epb_ground_tests(sleep test_sleep.py tunnel:1 tunnel:2 restart:1)
add_test(NAME stability_stiff_np1
         COMMAND ${EPB_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_stability.py stiff --np 1
                 --ground ${EPB_TEST_GROUND})
set_tests_properties(stability_stiff_np1 PROPERTIES ENVIRONMENT "${EPB_TEST_ENV}" TIMEOUT 1500
                     FIXTURES_REQUIRED tiny_ground)
foreach(np 1 2)
  add_test(NAME extreme_tunnel_np${np}
           COMMAND ${EPB_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_extreme.py tunnel --np ${np}
                   --ground ${EPB_TEST_GROUND})
  set_tests_properties(extreme_tunnel_np${np} PROPERTIES ENVIRONMENT "${EPB_TEST_ENV}" TIMEOUT 900
                       FIXTURES_REQUIRED tiny_ground)
endforeach()

# The project's code under ASan + UBSan, on the small decks (its own build).
add_test(NAME sanitized_decks
         COMMAND ${EPB_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_sanitized.py
                 --build-dir ${CMAKE_BINARY_DIR}/sanitized --ground ${EPB_TEST_GROUND})
set_tests_properties(sanitized_decks PROPERTIES TIMEOUT 1500 FIXTURES_REQUIRED tiny_ground)

# The study report on a four-case tiny study: every conclusion row filled from data.
add_test(NAME study_report_np1
         COMMAND ${EPB_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_report.py --np 1 --ground ${EPB_TEST_GROUND})
set_tests_properties(study_report_np1 PROPERTIES ENVIRONMENT "${EPB_TEST_ENV}" TIMEOUT 900
                     FIXTURES_REQUIRED tiny_ground)

# Two realizations of the tiny study (the fixture's ground and one of seed
# 2) gathered by post/resolution_report.py: means, spreads and verdict
# classes against the two reports.
add_test(NAME study_realizations_np1
         COMMAND ${EPB_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_report.py realizations --np 1
                 --ground ${EPB_TEST_GROUND})
set_tests_properties(study_realizations_np1 PROPERTIES ENVIRONMENT "${EPB_TEST_ENV}" TIMEOUT 900
                     FIXTURES_REQUIRED tiny_ground)

# post/run_demo.py (./epb demo, ./epb study): two tiny cases side by side,
# extended to a farther milestone (resumed), skipped when done, refused when
# asked to resume under other deck variables.
add_test(NAME run_demo_resume
         COMMAND ${EPB_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_run_demo.py --np 1 --ground ${EPB_TEST_GROUND})
set_tests_properties(run_demo_resume PROPERTIES ENVIRONMENT "${EPB_TEST_ENV}" TIMEOUT 900 PROCESSORS 2
                     FIXTURES_REQUIRED tiny_ground)

# One case killed with SIGKILL at a seeded random moment after its first
# periodic restart, then run_demo.py again: the resumed history.csv (one
# header) and last fields equal the straight run's byte for byte, 1 and 2
# ranks (the seeds put the kill in the first leg on 2 ranks, past the first
# milestone on 1).
foreach(np_seed 1:9 2:3)
  string(REPLACE ":" ";" parts ${np_seed})
  list(GET parts 0 np)
  list(GET parts 1 seed)
  add_test(NAME run_demo_kill_np${np}
           COMMAND ${EPB_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_run_demo.py kill --seed ${seed} --np ${np}
                   --ground ${EPB_TEST_GROUND})
  set_tests_properties(run_demo_kill_np${np} PROPERTIES ENVIRONMENT "${EPB_TEST_ENV}" TIMEOUT 900
                       PROCESSORS ${np} FIXTURES_REQUIRED tiny_ground)
endforeach()

# decks/cluster/submit_study.sh's refusals (no Slurm, no controller, an
# unknown scene, bad milestones) in one line each, before any sbatch; the
# chain's three sbatch calls against a stand-in sbatch.
add_test(NAME cluster_submit_errors COMMAND ${EPB_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_cluster.py errors)
set_tests_properties(cluster_submit_errors PROPERTIES ENVIRONMENT "${EPB_TEST_ENV}" TIMEOUT 120)
# The tiny study's jobs on a one-node Slurm on localhost (tests/slurm_cluster.py,
# as root; installs slurm-wlm and munge through ./epb install when missing):
# ground, four-case array on 2 ranks each, report; one case requeued, one
# warned of its wall time; the requeued case's history against the straight
# run's; a failing chain.  Label cluster: not in ./epb test; ./epb test
# cluster (ctest -L cluster).  About 6 min on 2 busy cores.
add_test(NAME cluster_slurm_np2 COMMAND ${EPB_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_cluster.py slurm --seed 1)
set_tests_properties(cluster_slurm_np2 PROPERTIES ENVIRONMENT "${EPB_TEST_ENV}" TIMEOUT 600 PROCESSORS 2
                     LABELS cluster SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
