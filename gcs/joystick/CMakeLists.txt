# skytrack::gcs_joystick — stick shaping (pure), the setpoint streamer (pure, clocked) and the SDL2 reader.
find_package(SDL2 REQUIRED)
find_package(fmt REQUIRED)
skytrack_library(NAME gcs_joystick SOURCES src/shaping.cpp src/streamer.cpp src/sdl_joystick.cpp
  PUBLIC skytrack::shared PRIVATE SDL2::SDL2 fmt::fmt)
