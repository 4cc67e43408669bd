# protocol/video — the live video stream's wire format, shared by the payload (which sends it) and the ground
# station (which plays it):
#   skytrack::video_stamp  the frame stamp inside the H.264 stream (an SEI unit: frame id + capture time).
#                          Pure bytes in, bytes out; built in the fuzz build too.
#   skytrack::videolink    GStreamer helpers and the receiver (RTP/UDP or RTSP → decoded BGR frames + stamps).
skytrack_library(NAME video_stamp SOURCES src/stamp.cpp)

if(NOT SKYTRACK_FUZZ)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(GST REQUIRED IMPORTED_TARGET gstreamer-1.0 gstreamer-app-1.0 gstreamer-net-1.0 gio-2.0)
  find_package(OpenCV REQUIRED COMPONENTS core)
  skytrack_library(NAME videolink SOURCES src/gst.cpp src/receiver.cpp
    PUBLIC skytrack::video_stamp skytrack::shared PkgConfig::GST opencv_core)
endif()

if(NOT SKYTRACK_FUZZ)
  find_package(CLI11 REQUIRED)
  add_executable(skytrack-video-probe tools/probe.cpp)
  target_link_libraries(skytrack-video-probe PRIVATE skytrack::videolink CLI11::CLI11)
  skytrack_warnings(skytrack-video-probe)
  set_source_files_properties(tools/probe.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
endif()
