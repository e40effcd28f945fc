tumbler_test(NAME io_json SOURCES test_json_writer.cpp LABELS unit MODULES config io)
