find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
skytrack_test(NAME loopback_camera SOURCES test_file_sources.cpp test_crop_and_devices.cpp
              LIBS skytrack::camera skytrack::testsupport opencv_imgcodecs opencv_videoio LABELS loopback)
