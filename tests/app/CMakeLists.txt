# Whole-program checks of the tumbler executable.
add_test(NAME app_restart COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart_check.sh $<TARGET_FILE:tumbler> 1)
add_test(NAME app_restart_np2 COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart_check.sh $<TARGET_FILE:tumbler> 2 ${TUMBLER_MPIEXEC} ${TUMBLER_MPIEXEC_FLAGS})
add_test(NAME app_bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input_check.sh $<TARGET_FILE:tumbler>)
set_tests_properties(app_restart app_bad_input PROPERTIES LABELS "regression" TIMEOUT 300)
set_tests_properties(app_restart_np2 PROPERTIES LABELS "regression;mpi" PROCESSORS 2 TIMEOUT 300)
add_test(NAME app_cases COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cases_check.sh $<TARGET_FILE:tumbler> ${CMAKE_SOURCE_DIR})
set_tests_properties(app_cases PROPERTIES LABELS "regression" TIMEOUT 300)
