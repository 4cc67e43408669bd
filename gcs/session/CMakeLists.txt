# skytrack::gcs_session — the folder a console or mission run leaves: session.tlog, frames/, telemetry.csv,
# events.log; and the overlay drawing shared with the console and replay.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
skytrack_library(NAME gcs_session SOURCES src/session_writer.cpp src/overlay.cpp src/telemetry_row.cpp
  PUBLIC skytrack::shared skytrack::protocol opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs)
