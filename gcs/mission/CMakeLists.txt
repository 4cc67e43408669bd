# skytrack::gcs_mission — mission files: parse + validate (pure, no protocol), and
# skytrack::gcs_runner, which runs them against a live Station.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
skytrack_library(NAME gcs_mission SOURCES src/mission_parse.cpp src/mission_validate.cpp
  PUBLIC skytrack::shared skytrack::config)

add_library(skytrack_gcs_runner STATIC src/runner.cpp)
add_library(skytrack::gcs_runner ALIAS skytrack_gcs_runner)
target_link_libraries(skytrack_gcs_runner PUBLIC skytrack::gcs_mission skytrack::gcs_client PRIVATE opencv_imgcodecs)
skytrack_warnings(skytrack_gcs_runner)
