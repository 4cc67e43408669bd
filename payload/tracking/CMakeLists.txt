# skytrack::tracking — the paper's ZNCC + rotation bank + Kalman window tracker, and the correlation-filter
# appearance model of the default preset (OpenCV, Eigen).
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(Eigen3 REQUIRED NO_MODULE)
skytrack_library(NAME tracking PRIVATE_SRC
  SOURCES src/params.cpp src/kalman.cpp src/matching.cpp src/search.cpp src/tracker.cpp src/fhog.cpp src/dcf.cpp
          src/colour_model.cpp src/scale_filter.cpp src/patch.cpp src/appearance.cpp src/tracker_cf.cpp
  SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS}
  PUBLIC skytrack::shared opencv_core opencv_imgproc Eigen3::Eigen)
