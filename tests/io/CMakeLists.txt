# io tests. Some check their output with python3 (json, xml.etree): hand them the real
# interpreter, since a version-manager shim on PATH costs most of a second per call.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sys; print(sys.executable)"
                  OUTPUT_VARIABLE tumbler_io_python OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0 OR NOT tumbler_io_python)
    set(tumbler_io_python ${Python3_EXECUTABLE})
  endif()
endif()

tumbler_test(NAME io_json SOURCES test_json_writer.cpp LABELS unit MODULES config io)
tumbler_test(NAME io_csv SOURCES test_particle_csv.cpp LABELS unit MODULES config io)
tumbler_test(NAME io_csv SOURCES test_particle_csv.cpp RANKS 2 LABELS mpi MODULES config io)
tumbler_test(NAME io_timeseries SOURCES test_timeseries_csv.cpp LABELS unit MODULES config io)
tumbler_test(NAME io_timeseries SOURCES test_timeseries_csv.cpp RANKS 2 LABELS mpi MODULES config io)
tumbler_test(NAME io_lammps_dump SOURCES test_lammps_dump.cpp LABELS unit MODULES config io)
tumbler_test(NAME io_snapshot SOURCES test_particle_snapshot.cpp LABELS unit MODULES config io)
tumbler_test(NAME io_snapshot SOURCES test_particle_snapshot.cpp RANKS 2 LABELS mpi MODULES config io)

if(Python3_Interpreter_FOUND)
  foreach(t io_json io_snapshot io_snapshot_np2)
    set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT "TUMBLER_PYTHON=${tumbler_io_python}")
  endforeach()
endif()

tumbler_test(NAME io_checkpoint SOURCES test_checkpoint.cpp LABELS unit MODULES config io)
tumbler_test(NAME io_checkpoint SOURCES test_checkpoint.cpp RANKS 2 LABELS mpi MODULES config io)
tumbler_test(NAME io_mutation SOURCES test_mutation.cpp LABELS unit MODULES config io)
tumbler_scale_timeouts()
