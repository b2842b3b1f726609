# tools/slurm/sweep.sbatch on a real single-node Slurm started by the test (label slurm; also long,
# so tools/test leaves it out: run it with `ctest -L slurm`). Skipped (exit 77) when Slurm cannot
# start here.
add_test(NAME slurm.sweep
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_sweep_test.sh $<TARGET_FILE:rtr>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm.sweep PROPERTIES LABELS "slurm;long" SKIP_RETURN_CODE 77 TIMEOUT 3600)
