skytrack_test(NAME test_video_stamp SOURCES test_stamp.cpp LIBS skytrack::video_stamp LABELS unit)
skytrack_test(NAME test_video_config SOURCES test_video_config.cpp LIBS skytrack::video LABELS unit)
