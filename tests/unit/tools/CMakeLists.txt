# The repository's own tools, tested on small trees the tests write (tools/check-size).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME CheckSize.NamesWhatIsOverTheLimitsOnTreesItWrites
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_check_size.py)
set_tests_properties(CheckSize.NamesWhatIsOverTheLimitsOnTreesItWrites PROPERTIES LABELS unit TIMEOUT 120)
