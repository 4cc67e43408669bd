# skytrack::gcs_joystick — stick shaping (pure), the setpoint streamer (pure, clocked) and the SDL2 reader.
find_package(SDL2 REQUIRED)
find_package(fmt REQUIRED)
add_library(skytrack_gcs_joystick STATIC src/shaping.cpp src/streamer.cpp src/sdl_joystick.cpp)
add_library(skytrack::gcs_joystick ALIAS skytrack_gcs_joystick)
target_include_directories(skytrack_gcs_joystick PUBLIC include)
target_link_libraries(skytrack_gcs_joystick PUBLIC skytrack::shared PRIVATE SDL2::SDL2 fmt::fmt)
skytrack_warnings(skytrack_gcs_joystick)
