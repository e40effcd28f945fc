# Test tiers (ctest labels): unit (kernels, no MPI), mpi (2 ranks), verification
# (analytic answers, observed orders), regression (small scenes against stored figures).
add_library(tumbler_test_main OBJECT support/test_main.cpp)
target_link_libraries(tumbler_test_main PUBLIC tumbler_deps Catch2::Catch2)

set(TUMBLER_TEST_SUPPORT_DIR ${CMAKE_CURRENT_SOURCE_DIR}/support)
set(TUMBLER_MPIEXEC ${MPIEXEC_EXECUTABLE})
# root on CI machines; oversubscribe lets 2-rank tests run on any core count
set(TUMBLER_MPIEXEC_FLAGS --allow-run-as-root --oversubscribe --bind-to none)

# tumbler_test(NAME <name> SOURCES <files> [RANKS n] [LABELS l...] [ARGS ...] [MODULES m...])
# Builds one Catch2 executable from SOURCES linked to the listed module object libraries
# (or to libtumbler when MODULES is empty) and registers it with ctest.
function(tumbler_test)
  cmake_parse_arguments(T "" "NAME;RANKS;TIMEOUT" "SOURCES;LABELS;ARGS;MODULES" ${ARGN})
  if(NOT TARGET test_${T_NAME}_exe)
    add_executable(test_${T_NAME}_exe ${T_SOURCES} $<TARGET_OBJECTS:tumbler_test_main>)
    if(T_MODULES)
      foreach(m ${T_MODULES})
        target_sources(test_${T_NAME}_exe PRIVATE $<TARGET_OBJECTS:tumbler_${m}>)
      endforeach()
      target_link_libraries(test_${T_NAME}_exe PRIVATE tumbler_deps Catch2::Catch2)
    else()
      target_link_libraries(test_${T_NAME}_exe PRIVATE libtumbler Catch2::Catch2)
    endif()
  endif()
  target_include_directories(test_${T_NAME}_exe PRIVATE ${TUMBLER_TEST_SUPPORT_DIR})
  if(NOT T_RANKS)
    set(T_RANKS 1)
  endif()
  if(T_RANKS GREATER 1)
    add_test(NAME ${T_NAME}_np${T_RANKS}
             COMMAND ${TUMBLER_MPIEXEC} ${TUMBLER_MPIEXEC_FLAGS} -n ${T_RANKS}
                     $<TARGET_FILE:test_${T_NAME}_exe> ${T_ARGS})
    set(tname ${T_NAME}_np${T_RANKS})
    list(APPEND T_LABELS mpi)
  else()
    add_test(NAME ${T_NAME} COMMAND test_${T_NAME}_exe ${T_ARGS})
    set(tname ${T_NAME})
  endif()
  # quick: the edit-test loop's set (ctest -L quick, under a minute on 2 cores): every unit test,
  # and the short runs each directory names (tumbler_quick)
  if("unit" IN_LIST T_LABELS)
    list(APPEND T_LABELS quick)
  endif()
  set_tests_properties(${tname} PROPERTIES LABELS "${T_LABELS}" PROCESSORS ${T_RANKS}
                       ENVIRONMENT "TUMBLER_SOURCE_DIR=${CMAKE_SOURCE_DIR};TUMBLER_BINARY_DIR=${CMAKE_BINARY_DIR}")
  if(T_TIMEOUT)
    set_tests_properties(${tname} PROPERTIES TIMEOUT ${T_TIMEOUT})
  else()
    set_tests_properties(${tname} PROPERTIES TIMEOUT 300)
  endif()
endfunction()

# Sanitized builds (-DTUMBLER_SANITIZE=ON) run several times slower: each directory ends with
# tumbler_scale_timeouts(), which gives its tests this many times their limit there.
if(TUMBLER_SANITIZE)
  set(TUMBLER_TIMEOUT_SCALE 5)
else()
  set(TUMBLER_TIMEOUT_SCALE 1)
endif()
function(tumbler_scale_timeouts)
  if(TUMBLER_TIMEOUT_SCALE EQUAL 1)
    return()
  endif()
  get_property(tests DIRECTORY PROPERTY TESTS)
  foreach(t ${tests})
    get_test_property(${t} TIMEOUT limit)
    if(NOT limit)
      set(limit 1500) # ctest's default
    endif()
    math(EXPR limit "${limit} * ${TUMBLER_TIMEOUT_SCALE}")
    set_tests_properties(${t} PROPERTIES TIMEOUT ${limit})
  endforeach()
endfunction()

# Adds the label quick to tests of the calling directory (short runs of each app and module).
function(tumbler_quick)
  foreach(t ${ARGN})
    set_property(TEST ${t} APPEND PROPERTY LABELS quick)
  endforeach()
endfunction()

foreach(d config analysis io dem fluid coupling app tools)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
