include(Catch)

# One Catch2 executable for the whole suite; each test case carries exactly one label tag,
# and each tag becomes a CTest label: ctest -L unit, -L validation, -L stability, -L md.
add_executable(viscogas_tests
  main.cpp
  physics/test_gas.cpp
  physics/test_collision_model.cpp
  physics/test_hcs.cpp
  linear/test_modes.cpp
  linear/test_cvode.cpp
  cases/test_case.cpp
  app/test_run_linear.cpp
  app/test_run_hydro.cpp
  app/test_run_hydro_resume.cpp
  app/test_run_md.cpp
  hydro/test_hydro_validation.cpp
  hydro/test_hydro_invariants.cpp
  hydro/test_hydro_imex.cpp
  hydro/test_hydro_initial.cpp
  md/test_md.cpp
  md/test_md_vs_hydro.cpp
  md/test_event_calendar.cpp)
target_link_libraries(viscogas_tests PRIVATE viscogas_app viscogas_hydro viscogas_md Catch2::Catch2)
target_compile_definitions(viscogas_tests PRIVATE VISCOGAS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Add a label here when its first test exists (Catch warns about an empty filter).
foreach(label unit validation stability md)
  catch_discover_tests(viscogas_tests TEST_SPEC "[${label}]" TEST_PREFIX "${label}: "
                       PROPERTIES LABELS ${label})
endforeach()

# Command-line behaviour: exit codes and message text, on the built binary.
add_test(NAME "cli: exit codes and messages"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.sh $<TARGET_FILE:viscogas>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data)
set_tests_properties("cli: exit codes and messages" PROPERTIES LABELS cli)
add_test(NAME "cli: every case in cases/ validates" COMMAND viscogas check --all)
set_tests_properties("cli: every case in cases/ validates" PROPERTIES LABELS cli)
add_test(NAME "cli: tools/md_ensemble.py runs, summarises and resumes seeds"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_md_ensemble.sh $<TARGET_FILE:viscogas>)
set_tests_properties("cli: tools/md_ensemble.py runs, summarises and resumes seeds" PROPERTIES LABELS cli)
add_test(NAME "cli: tools/convergence.py runs tolerance, step and grid studies"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_convergence.sh $<TARGET_FILE:viscogas>)
set_tests_properties("cli: tools/convergence.py runs tolerance, step and grid studies" PROPERTIES LABELS cli)
add_test(NAME "robustness: damaged checkpoints are refused with exit 2, naming what is wrong"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_checkpoints.sh $<TARGET_FILE:viscogas>)
set_tests_properties("robustness: damaged checkpoints are refused with exit 2, naming what is wrong"
                     PROPERTIES LABELS robustness)
add_test(NAME "robustness: damaged checkpoints under valgrind: exit 2 within 5 s, no memcheck error"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_checkpoints.sh $<TARGET_FILE:viscogas> valgrind)
set_tests_properties("robustness: damaged checkpoints under valgrind: exit 2 within 5 s, no memcheck error"
                     PROPERTIES LABELS robustness COST 400)
add_test(NAME "robustness: md and hydro runs killed before each rename and at random resume exactly or are refused"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_kill.sh $<TARGET_FILE:viscogas>)
set_tests_properties("robustness: md and hydro runs killed before each rename and at random resume exactly or are refused"
                     PROPERTIES LABELS robustness COST 300)
add_test(NAME "robustness: malformed case files and bad command lines: exit 2, a message, no output"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_malformed.sh $<TARGET_FILE:viscogas>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data)
set_tests_properties("robustness: malformed case files and bad command lines: exit 2, a message, no output"
                     PROPERTIES LABELS robustness)
add_test(NAME "cli: XDMF files match their HDF5 and open in ParaView in the x-y plane (skipped without pvpython)"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_xdmf.sh $<TARGET_FILE:viscogas>)
set_tests_properties("cli: XDMF files match their HDF5 and open in ParaView in the x-y plane (skipped without pvpython)"
                     PROPERTIES LABELS cli)
add_test(NAME "cli: tools/report.py: Figs. 1-5, figures that exist, every number from a summary.json"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_report.sh $<TARGET_FILE:viscogas>)
set_tests_properties("cli: tools/report.py: Figs. 1-5, figures that exist, every number from a summary.json"
                     PROPERTIES LABELS cli)
add_test(NAME "cli: tools/md_transport.py's fits recover a heat mode under a sound wave and a line in ln(1/k)"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_md_transport_fit.sh)
set_tests_properties("cli: tools/md_transport.py's fits recover a heat mode under a sound wave and a line in ln(1/k)"
                     PROPERTIES LABELS cli)
add_test(NAME "cli: tools/md_green_kubo.py's MSD and mode-coupling sum on synthetic data"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_md_green_kubo.sh)
set_tests_properties("cli: tools/md_green_kubo.py's MSD and mode-coupling sum on synthetic data"
                     PROPERTIES LABELS cli)
add_test(NAME "cli: tools/sonine_disks.py gives eta0 and kappa0 at order 1 and rises with the order"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_sonine_disks.sh)
set_tests_properties("cli: tools/sonine_disks.py gives eta0 and kappa0 at order 1 and rises with the order"
                     PROPERTIES LABELS cli)

# The stress-* cases, reduced, explicit and IMEX: they end as expected, and stay physical.
add_test(NAME "stress: every stress-* case ends as documented, positive, conserving, below the packing limit"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_stress.py $<TARGET_FILE:viscogas>)
set_tests_properties("stress: every stress-* case ends as documented, positive, conserving, below the packing limit"
                     PROPERTIES LABELS stress COST 300)

# The hydro on many ranks (mpirun, oversubscribed: CI has 2 cores).
find_program(VISCOGAS_MPIEXEC NAMES mpiexec mpirun REQUIRED)
add_test(NAME "mpi: every explicit stepper on 1-4 ranks gives the serial run, IMEX with GMRES + PFMG to its tolerance, checkpoints move between rank counts"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_mpi.sh $<TARGET_FILE:viscogas> ${VISCOGAS_MPIEXEC})
set_tests_properties("mpi: every explicit stepper on 1-4 ranks gives the serial run, IMEX with GMRES + PFMG to its tolerance, checkpoints move between rank counts"
                     PROPERTIES LABELS mpi COST 500 PROCESSORS 2)

# Every case, cut short, under valgrind's memcheck (uninitialised reads and file bytes).
add_test(NAME "memcheck: every case in cases/, cut short, and checkpoint resumptions under valgrind"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_memcheck.sh $<TARGET_FILE:viscogas>)
set_tests_properties("memcheck: every case in cases/, cut short, and checkpoint resumptions under valgrind"
                     PROPERTIES LABELS memcheck COST 1000)  # ~90 s: started first under -j
