# Fluid module tests (issue 3). Every verification test also runs on 2 ranks and then compares
# its parallel answer with a serial one computed inside the same run (PETSC_COMM_SELF).
set(FLUID_ARGS -- -options_left 0)
foreach(t mms annulus spinup hydrostatic projection)
  tumbler_test(NAME fluid_${t} SOURCES test_${t}.cpp LABELS verification MODULES config fluid ARGS ${FLUID_ARGS})
  tumbler_test(NAME fluid_${t} SOURCES test_${t}.cpp LABELS verification MODULES config fluid RANKS 2 ARGS ${FLUID_ARGS})
endforeach()
