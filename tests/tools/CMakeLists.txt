# The study tools (tools/sweep.py and tools/sweeplib): the sweep driver on a tiny sweep, resumed
# after a kill, its SLURM script, the steady-state test, bad sweep files and the figures.
find_package(Python3 COMPONENTS Interpreter QUIET)
add_test(NAME tools_sweep COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/sweep_check.py $<TARGET_FILE:tumbler> ${CMAKE_SOURCE_DIR})
set_tests_properties(tools_sweep PROPERTIES LABELS "regression" PROCESSORS 2 TIMEOUT 600)
tumbler_scale_timeouts()
