# skytrack::gcs_client — the ground station's protocol logic (GroundStation: messages in/out, time
# passed in), its configuration, GroundLink, which puts it on real links, and LiveVideo, which plays the
# payload's live stream (skytrack::videolink) for the console.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(fmt REQUIRED)
file(GLOB client_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
skytrack_library(NAME gcs_client PRIVATE_SRC SOURCES ${client_sources}
  PUBLIC skytrack::shared skytrack::config skytrack::protocol skytrack::transfer skytrack::gcs_joystick
         skytrack::gcs_session skytrack::videolink
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs fmt::fmt)
