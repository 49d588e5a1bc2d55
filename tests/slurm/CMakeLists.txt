# `mavex sweep --emit slurm` under a real one-node Slurm cluster started by the test itself (as
# root; skipped otherwise. Slurm missing fails it: scripts/setup.sh test installs it).
add_test(NAME slurm_sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_sweep_test.sh $<TARGET_FILE:mavex> ${PROJECT_SOURCE_DIR})
# RUN_SERIAL: its cluster runs the array one 2-CPU task at a time, alone on the machine.
set_tests_properties(slurm_sweep PROPERTIES LABELS slurm TIMEOUT 300 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
