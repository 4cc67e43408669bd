skytrack_test(NAME unit_camera SOURCES test_uri.cpp test_sim_camera.cpp
              LIBS skytrack::camera skytrack::testsupport LABELS unit)
