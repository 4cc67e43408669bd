# skytrack::sim — the simulated world (ground map, moving target, decoys, effects) and its ground truth.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
skytrack_library(NAME sim PRIVATE_SRC
  SOURCES src/config.cpp src/config_yaml.cpp src/path.cpp src/procedural.cpp src/effects.cpp src/simulator.cpp
          src/truth.cpp
  SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS}
  PUBLIC skytrack::shared skytrack::config opencv_core opencv_imgproc
  PRIVATE opencv_imgcodecs)

find_package(CLI11 REQUIRED)
add_executable(skytrack-sim-snapshot tools/snapshot.cpp)
target_link_libraries(skytrack-sim-snapshot PRIVATE skytrack::sim opencv_imgcodecs CLI11::CLI11)
skytrack_warnings(skytrack-sim-snapshot)
# g++ 12 at -O2 reports a false "potential null pointer dereference" inside CLI11's detail::split().
target_compile_options(skytrack-sim-snapshot PRIVATE -Wno-null-dereference)

# The embedded default world's template, generated (never committed) for configs that name it:
# build/share/skytrack/sim-default-template.png
set(SKYTRACK_SIM_DEFAULT_TEMPLATE ${PROJECT_BINARY_DIR}/share/skytrack/sim-default-template.png
    CACHE INTERNAL "template PNG of the embedded default sim target")
add_custom_command(OUTPUT ${SKYTRACK_SIM_DEFAULT_TEMPLATE}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/share/skytrack
  COMMAND skytrack-sim-snapshot --out ${SKYTRACK_SIM_DEFAULT_TEMPLATE}
  DEPENDS skytrack-sim-snapshot
  COMMENT "Writing the embedded default sim template")
add_custom_target(sim_default_template ALL DEPENDS ${SKYTRACK_SIM_DEFAULT_TEMPLATE})
