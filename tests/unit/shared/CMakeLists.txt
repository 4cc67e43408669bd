skytrack_test(NAME unit_shared SOURCES test_clock.cpp test_support.cpp
              LIBS skytrack::shared skytrack::testsupport LABELS unit)
