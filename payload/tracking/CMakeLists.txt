# skytrack::tracking — the paper's ZNCC + rotation bank + Kalman window tracker, and the correlation-filter
# appearance model of the default preset (OpenCV, Eigen).
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(skytrack_tracking STATIC src/params.cpp src/kalman.cpp src/matching.cpp src/search.cpp src/tracker.cpp
            src/fhog.cpp src/dcf.cpp src/colour_model.cpp src/scale_filter.cpp src/patch.cpp src/appearance.cpp
            src/tracker_cf.cpp)
add_library(skytrack::tracking ALIAS skytrack_tracking)
target_include_directories(skytrack_tracking PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(skytrack_tracking SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(skytrack_tracking PUBLIC skytrack::shared opencv_core opencv_imgproc Eigen3::Eigen)
skytrack_warnings(skytrack_tracking)
