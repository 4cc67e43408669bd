# skytrack::gcs_session — the folder a console or mission run leaves: session.tlog, frames/, telemetry.csv,
# events.log; and the overlay drawing shared with the console and replay.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(skytrack_gcs_session STATIC src/session_writer.cpp src/overlay.cpp src/telemetry_row.cpp)
add_library(skytrack::gcs_session ALIAS skytrack_gcs_session)
target_include_directories(skytrack_gcs_session PUBLIC include)
target_link_libraries(skytrack_gcs_session PUBLIC skytrack::shared skytrack::protocol opencv_core PRIVATE opencv_imgproc opencv_imgcodecs)
skytrack_warnings(skytrack_gcs_session)
