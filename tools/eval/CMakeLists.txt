# skytrack::evalkit — sequences (OTB/TLP), OTB metrics, tracker adapters (our presets and OpenCV's),
# the lock-step runner, CSV/table/boxes and plots; skytrack-eval is its command line.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs video tracking)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)

add_library(skytrack_evalkit STATIC
  src/dataset.cpp src/metrics.cpp src/trackers.cpp src/opencv_trackers.cpp
  src/runner.cpp src/report.cpp src/plots.cpp src/cross_validate.cpp)
add_library(skytrack::evalkit ALIAS skytrack_evalkit)
target_include_directories(skytrack_evalkit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(skytrack_evalkit SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(skytrack_evalkit PUBLIC skytrack::shared ${OpenCV_LIBS} PRIVATE fmt::fmt)
target_sources(skytrack_evalkit PRIVATE src/skytrack_presets.cpp)
target_link_libraries(skytrack_evalkit PRIVATE skytrack::tracking)
skytrack_warnings(skytrack_evalkit)

add_executable(skytrack-eval src/main.cpp)
target_link_libraries(skytrack-eval PRIVATE skytrack::evalkit CLI11::CLI11 fmt::fmt)
skytrack_warnings(skytrack-eval)
