# skytrack::gcs_console — the interactive terminal UI (ncurses + libchafa), its pure key handling,
# and the optional OpenCV (Qt) view window.
find_package(PkgConfig REQUIRED)
find_package(fmt REQUIRED)
pkg_check_modules(CHAFA REQUIRED IMPORTED_TARGET chafa)
pkg_check_modules(NCURSESW REQUIRED IMPORTED_TARGET ncursesw)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs highgui)
skytrack_library(NAME gcs_console PRIVATE_SRC
  SOURCES src/controller.cpp src/frame_renderer.cpp src/terminal_graphics.cpp src/console_ui.cpp
          src/console_draw.cpp src/view_window.cpp
  PUBLIC skytrack::gcs_client skytrack::gcs_joystick skytrack::gcs_session opencv_core
  PRIVATE fmt::fmt PkgConfig::CHAFA PkgConfig::NCURSESW opencv_imgproc opencv_imgcodecs opencv_highgui
          skytrack::gcs_runner)
