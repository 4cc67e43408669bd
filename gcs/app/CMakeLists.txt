# skytrack-gcs: console | run MISSION.yaml | keygen | replay SESSION.tlog
find_package(CLI11 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(skytrack-gcs src/main.cpp src/replay.cpp src/keygen.cpp)
target_include_directories(skytrack-gcs PRIVATE src)
target_link_libraries(skytrack-gcs PRIVATE skytrack::gcs_runner skytrack::gcs_client skytrack::gcs_console
                      CLI11::CLI11 opencv_imgcodecs)
skytrack_warnings(skytrack-gcs)
