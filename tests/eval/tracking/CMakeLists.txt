# The default preset against precision floors on ../shared/data (skipped when absent). Runs the real
# skytrack-eval program, so it is built first.
skytrack_test(NAME eval_tracking SOURCES test_precision_floors.cpp LIBS skytrack::testsupport LABELS eval TIMEOUT 300)
add_dependencies(eval_tracking skytrack-eval)
# Re-acquisition after a jump on a real sequence, through the tracker library (skipped without the data).
skytrack_test(NAME eval_reacquisition SOURCES test_reacquisition.cpp
              LIBS skytrack::tracking skytrack::testsupport opencv_imgcodecs LABELS eval TIMEOUT 120)
