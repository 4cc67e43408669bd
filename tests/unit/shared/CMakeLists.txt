skytrack_test(NAME unit_shared SOURCES test_clock.cpp test_support.cpp test_file.cpp test_main_guard.cpp test_image_header.cpp
              LIBS skytrack::shared skytrack::testsupport LABELS unit)
skytrack_test(NAME unit_config_reader SOURCES test_config_reader.cpp
              LIBS skytrack::config skytrack::testsupport LABELS unit)
