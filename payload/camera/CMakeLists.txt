# skytrack::camera — one Camera interface, sources by URI: v4l2:, file:, images:, sim:, crop:.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
skytrack_library(NAME camera PRIVATE_SRC
  SOURCES src/uri.cpp src/sources.cpp src/file_cameras.cpp src/sim_camera.cpp src/v4l2_camera.cpp src/factory.cpp
  PUBLIC skytrack::shared skytrack::sim opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs opencv_videoio)
