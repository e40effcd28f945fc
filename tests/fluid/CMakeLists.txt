# Fluid module tests (issue 3). Every verification test also runs on 2 ranks and then compares
# its parallel answer with a serial one computed inside the same run (PETSC_COMM_SELF).
set(FLUID_ARGS -- -options_left)
foreach(t mms annulus spinup hydrostatic projection drag io recipes viscous_stress matrix_slots solids_correction)
  tumbler_test(NAME fluid_${t} SOURCES test_${t}.cpp LABELS verification MODULES config fluid ARGS ${FLUID_ARGS})
  tumbler_test(NAME fluid_${t} SOURCES test_${t}.cpp LABELS verification MODULES config fluid RANKS 2 ARGS ${FLUID_ARGS})
endforeach()
# the fluid-only scene (app::run_fluid_only, from libtumbler)
tumbler_test(NAME fluid_run_only SOURCES test_run_fluid_only.cpp LABELS regression ARGS ${FLUID_ARGS})
tumbler_test(NAME fluid_run_only SOURCES test_run_fluid_only.cpp LABELS regression RANKS 2 ARGS ${FLUID_ARGS})

# Benchmarks (outside ctest): bench/fluid/run_fluid_bench.py drives this program.
add_executable(bench_fluid EXCLUDE_FROM_ALL ${CMAKE_SOURCE_DIR}/bench/fluid/bench_fluid.cpp)
target_link_libraries(bench_fluid PRIVATE libtumbler)
# the quick set (tests/CMakeLists.txt): short runs of this directory
tumbler_quick(fluid_run_only fluid_projection fluid_matrix_slots_np2)
tumbler_scale_timeouts()
