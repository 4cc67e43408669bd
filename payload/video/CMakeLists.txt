# skytrack::video — the payload's live video stream: camera frames → H.264 RTP over UDP, or an RTSP server
# (gst-rtsp-server), with the track box burned in or not and every unit stamped with its frame id and capture
# time (protocol/video). Debian packages: libgstreamer1.0-dev libgstreamer-plugins-base1.0-dev
# libgstrtspserver-1.0-dev and the plugins gstreamer1.0-plugins-{base,good,ugly} gstreamer1.0-libav.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GST_VIDEO REQUIRED IMPORTED_TARGET gstreamer-1.0 gstreamer-app-1.0 gstreamer-rtsp-server-1.0)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
skytrack_library(NAME video PRIVATE_SRC SOURCES src/config.cpp src/stream.cpp src/rtsp_server.cpp
  PUBLIC skytrack::camera skytrack::shared opencv_core
  PRIVATE skytrack::videolink PkgConfig::GST_VIDEO opencv_imgproc)
