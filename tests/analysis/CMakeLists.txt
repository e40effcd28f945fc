tumbler_test(NAME analysis_lacey SOURCES test_lacey.cpp LABELS unit MODULES config io analysis)
tumbler_test(NAME analysis_contact_ratio SOURCES test_contact_ratio.cpp LABELS unit MODULES config io analysis)
tumbler_test(NAME analysis_gamma SOURCES test_gamma.cpp LABELS unit verification MODULES config io analysis)
tumbler_test(NAME analysis_fit SOURCES test_fit.cpp LABELS unit MODULES config io analysis)
