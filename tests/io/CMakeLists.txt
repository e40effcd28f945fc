tumbler_test(NAME io_json SOURCES test_json_writer.cpp LABELS unit MODULES config io)
tumbler_test(NAME io_csv SOURCES test_particle_csv.cpp LABELS unit MODULES config io)
tumbler_test(NAME io_csv SOURCES test_particle_csv.cpp RANKS 2 LABELS mpi MODULES config io)
