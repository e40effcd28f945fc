# DEM verification tests: analytic answers through the whole solver (restitution, Coulomb
# sliding, rolling resistance, energy, rotating walls, order of the integrator), bad input,
# and 1 vs 2 ranks.
tumbler_test(NAME dem_restitution SOURCES test_restitution.cpp LABELS verification MODULES config io dem)
tumbler_test(NAME dem_friction SOURCES test_friction.cpp LABELS verification MODULES config io dem)
tumbler_test(NAME dem_energy_order SOURCES test_energy_order.cpp LABELS verification MODULES config io dem)
tumbler_test(NAME dem_walls SOURCES test_walls.cpp LABELS verification MODULES config io dem)
tumbler_test(NAME dem_inputs SOURCES test_inputs.cpp LABELS unit MODULES config io dem)
tumbler_test(NAME dem_decomposition SOURCES test_decomposition.cpp LABELS unit MODULES config io dem)
tumbler_test(NAME dem_ranks SOURCES test_ranks.cpp RANKS 2 LABELS verification MODULES config io dem)
tumbler_test(NAME dem_ranks SOURCES test_ranks.cpp RANKS 8 LABELS verification MODULES config io dem)
tumbler_test(NAME dem_contact SOURCES test_contact.cpp LABELS unit MODULES config io dem)
tumbler_test(NAME dem_contact_block SOURCES test_contact_block.cpp LABELS unit MODULES config io dem)
tumbler_test(NAME dem_damping_calibration SOURCES test_damping_calibration.cpp LABELS verification MODULES config io dem)
tumbler_test(NAME dem_materials SOURCES test_materials.cpp LABELS verification MODULES config io dem)
tumbler_test(NAME dem_neighbor_list SOURCES test_neighbor_list.cpp LABELS unit MODULES config io dem)
tumbler_test(NAME dem_contact_history SOURCES test_contact_history.cpp LABELS unit MODULES config io dem)
tumbler_test(NAME dem_contact_history SOURCES test_contact_history.cpp RANKS 2 MODULES config io dem)
tumbler_test(NAME dem_checkpoint_compat SOURCES test_checkpoint_compat.cpp LABELS unit MODULES config io dem)
# Benchmark (outside ctest): bench/dem_drum/loop_shape.sh builds and runs it.
add_executable(bench_loop_shape EXCLUDE_FROM_ALL ${CMAKE_SOURCE_DIR}/bench/dem_drum/loop_shape.cpp)
target_link_libraries(bench_loop_shape PRIVATE libtumbler)
target_compile_options(bench_loop_shape PRIVATE -fopenmp-simd -fno-math-errno -fno-trapping-math)
# the quick set (tests/CMakeLists.txt): short runs of this directory
tumbler_quick(dem_ranks_np2 dem_contact dem_walls)
tumbler_scale_timeouts()
# a portable x86-64 build carries the block kernel for wider vectors too: their objects must not
# leak code for those instructions into the rest of the library
if(TUMBLER_BLOCK_DISPATCH)
  add_test(NAME dem_wide_kernel_symbols COMMAND ${CMAKE_COMMAND} "-DOBJECTS=$<TARGET_OBJECTS:tumbler_dem>" -DNM=${CMAKE_NM}
           -P ${CMAKE_CURRENT_SOURCE_DIR}/wide_kernel_symbols.cmake)
  set_tests_properties(dem_wide_kernel_symbols PROPERTIES LABELS "unit")
endif()
