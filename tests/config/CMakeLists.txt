tumbler_test(NAME config_options SOURCES test_options.cpp LABELS unit MODULES config)
tumbler_scale_timeouts()
