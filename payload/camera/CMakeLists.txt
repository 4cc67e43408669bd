# skytrack::camera — one Camera interface, sources by URI: v4l2:, file:, images:, sim:, crop:.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
add_library(skytrack_camera STATIC
  src/uri.cpp src/sources.cpp src/file_cameras.cpp src/sim_camera.cpp src/v4l2_camera.cpp src/factory.cpp)
add_library(skytrack::camera ALIAS skytrack_camera)
target_include_directories(skytrack_camera PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(skytrack_camera PUBLIC skytrack::shared skytrack::sim opencv_core
                      PRIVATE opencv_imgproc opencv_imgcodecs opencv_videoio)
skytrack_warnings(skytrack_camera)
