# skytrack::gcs_client — the ground station's protocol logic (GroundStation: messages in/out, time
# passed in), its configuration, GroundLink, which puts it on real links, and LiveVideo, which plays the
# payload's live stream (skytrack::videolink) for the console.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(fmt REQUIRED)
file(GLOB client_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(skytrack_gcs_client STATIC ${client_sources})
add_library(skytrack::gcs_client ALIAS skytrack_gcs_client)
target_include_directories(skytrack_gcs_client PUBLIC include PRIVATE src)
target_link_libraries(skytrack_gcs_client
  PUBLIC skytrack::shared skytrack::config skytrack::protocol skytrack::transfer skytrack::gcs_joystick
         skytrack::gcs_session skytrack::videolink
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs fmt::fmt)
skytrack_warnings(skytrack_gcs_client)
