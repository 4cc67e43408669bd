find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
skytrack_test(NAME unit_eval SOURCES test_dataset.cpp test_metrics.cpp test_report.cpp test_cross_validate.cpp
              LIBS skytrack::evalkit skytrack::testsupport LABELS unit)
# Runs the real skytrack-eval program on synthetic sequences it writes itself.
skytrack_test(NAME unit_eval_cli SOURCES test_cli.cpp LIBS skytrack::testsupport ${OpenCV_LIBS} LABELS unit)
target_include_directories(unit_eval_cli SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
add_dependencies(unit_eval_cli skytrack-eval)
