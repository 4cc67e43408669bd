skytrack_test(NAME unit_tracking
              SOURCES test_zncc.cpp test_kalman.cpp test_tracker.cpp test_synthetic.cpp test_appearance.cpp synthetic_scene.cpp
              LIBS skytrack::tracking opencv_imgproc LABELS unit)
