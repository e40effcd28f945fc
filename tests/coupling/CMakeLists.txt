# Coupling unit tests. The drag laws are listed by file, with only the config module, so that
# this test builds on its own (no dem, fluid or the rest of src/coupling needed).
set(DRAG_LAW_SOURCES drag_gidaspow drag_gidaspow_cfdem drag_schiller_naumann drag_di_felice drag_beetstra drag_registry)
list(TRANSFORM DRAG_LAW_SOURCES PREPEND ${CMAKE_SOURCE_DIR}/src/coupling/)
list(TRANSFORM DRAG_LAW_SOURCES APPEND .cpp)
tumbler_test(NAME coupling_drag SOURCES test_drag.cpp ${DRAG_LAW_SOURCES} LABELS unit MODULES config)

tumbler_test(NAME coupling_kernels SOURCES test_kernels.cpp LABELS unit MODULES config coupling dem fluid io)
foreach(n 1 2 3)
  tumbler_test(NAME coupling_deposition SOURCES test_deposition.cpp LABELS verification RANKS ${n} ARGS -- -options_left)
endforeach()
tumbler_test(NAME coupling_settling SOURCES test_settling.cpp LABELS verification ARGS -- -options_left)
tumbler_test(NAME coupling_settling SOURCES test_settling.cpp LABELS verification RANKS 2 ARGS -- -options_left)
# verification of the coupling against analytic answers (Ergun, Richardson-Zaki, buoyancy, momentum
# conservation of the exchange, added mass); linked to the module object libraries they need, not to libtumbler
foreach(t ergun fluidization buoyancy momentum added_mass)
  tumbler_test(NAME coupling_${t} SOURCES test_${t}.cpp LABELS verification MODULES config coupling dem fluid io ARGS -- -options_left)
  tumbler_test(NAME coupling_${t} SOURCES test_${t}.cpp LABELS verification MODULES config coupling dem fluid io RANKS 2 ARGS -- -options_left)
endforeach()
# the quick set (tests/CMakeLists.txt): short runs of this directory
tumbler_quick(coupling_momentum coupling_drag coupling_deposition_np2)
tumbler_scale_timeouts()
