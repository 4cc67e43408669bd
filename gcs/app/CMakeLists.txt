# skytrack-gcs: console | run MISSION.yaml | keygen | replay SESSION.tlog
find_package(CLI11 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(skytrack-gcs src/main.cpp src/replay.cpp src/keygen.cpp)
target_include_directories(skytrack-gcs PRIVATE src)
target_link_libraries(skytrack-gcs PRIVATE skytrack::gcs_runner skytrack::gcs_client skytrack::gcs_console
                      CLI11::CLI11 opencv_imgcodecs)
skytrack_warnings(skytrack-gcs)
# g++ 12 at -O2 reports a false "potential null pointer dereference" inside CLI11's detail::split() (the
# same as payload/app's options.cpp and skytrack-sim-snapshot).
set_source_files_properties(src/main.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
