# Coupling unit tests. The drag laws are listed by file, with only the config module, so that
# this test builds on its own (no dem, fluid or the rest of src/coupling needed).
set(DRAG_LAW_SOURCES drag_gidaspow drag_gidaspow_cfdem drag_schiller_naumann drag_di_felice drag_beetstra drag_registry)
list(TRANSFORM DRAG_LAW_SOURCES PREPEND ${CMAKE_SOURCE_DIR}/src/coupling/)
list(TRANSFORM DRAG_LAW_SOURCES APPEND .cpp)
