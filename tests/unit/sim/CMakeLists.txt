skytrack_test(NAME unit_sim SOURCES test_sim_config.cpp test_simulator.cpp test_sim_effects.cpp
              LIBS skytrack::sim skytrack::testsupport opencv_imgcodecs LABELS unit)
