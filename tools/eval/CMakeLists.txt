# skytrack::evalkit — sequences (OTB/TLP), OTB metrics, tracker adapters (our presets and OpenCV's),
# the lock-step runner, CSV/table/boxes and plots; skytrack-eval is its command line.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs video tracking)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)

skytrack_library(NAME evalkit PRIVATE_SRC
  SOURCES src/dataset.cpp src/metrics.cpp src/trackers.cpp src/opencv_trackers.cpp
          src/runner.cpp src/report.cpp src/plots.cpp src/cross_validate.cpp
  SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS}
  PUBLIC skytrack::shared ${OpenCV_LIBS}
  PRIVATE fmt::fmt)
target_sources(skytrack_evalkit PRIVATE src/skytrack_presets.cpp)
target_link_libraries(skytrack_evalkit PRIVATE skytrack::tracking)

add_executable(skytrack-eval src/main.cpp)
target_link_libraries(skytrack-eval PRIVATE skytrack::evalkit CLI11::CLI11 fmt::fmt)
skytrack_warnings(skytrack-eval)
