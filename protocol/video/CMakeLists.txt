# protocol/video — the live video stream's wire format, shared by the payload (which sends it) and the ground
# station (which plays it):
#   skytrack::video_stamp  the frame stamp inside the H.264 stream (an SEI unit: frame id + capture time).
#                          Pure bytes in, bytes out; built in the fuzz build too.
#   skytrack::videolink    GStreamer helpers and the receiver (RTP/UDP or RTSP → decoded BGR frames + stamps).
add_library(skytrack_video_stamp STATIC src/stamp.cpp)
add_library(skytrack::video_stamp ALIAS skytrack_video_stamp)
target_include_directories(skytrack_video_stamp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
skytrack_warnings(skytrack_video_stamp)

if(NOT SKYTRACK_FUZZ)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(GST REQUIRED IMPORTED_TARGET gstreamer-1.0 gstreamer-app-1.0 gstreamer-net-1.0 gio-2.0)
  find_package(OpenCV REQUIRED COMPONENTS core)
  add_library(skytrack_videolink STATIC src/gst.cpp src/receiver.cpp)
  add_library(skytrack::videolink ALIAS skytrack_videolink)
  target_include_directories(skytrack_videolink PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(skytrack_videolink PUBLIC skytrack::video_stamp skytrack::shared PkgConfig::GST opencv_core)
  skytrack_warnings(skytrack_videolink)
endif()

if(NOT SKYTRACK_FUZZ)
  find_package(CLI11 REQUIRED)
  add_executable(skytrack-video-probe tools/probe.cpp)
  target_link_libraries(skytrack-video-probe PRIVATE skytrack::videolink CLI11::CLI11)
  skytrack_warnings(skytrack-video-probe)
  set_source_files_properties(tools/probe.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
endif()
