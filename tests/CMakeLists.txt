# Tests mirror the folders (STYLE.md 13): tests/<tier>/<area>/CMakeLists.txt, each declaring its
# executables with skytrack_test(... LABELS <tier>). Tiers: unit loopback conformance fuzz e2e eval.
find_package(GTest REQUIRED)
include(GoogleTest)

if(NOT SKYTRACK_FUZZ)
  add_subdirectory(support)
endif()

# Every area is named here, so a folder that loses its CMakeLists.txt fails the configure step.
if(SKYTRACK_FUZZ)
  set(areas fuzz/protocol fuzz/transfer)
else()
  set(areas
    unit/camera unit/eval unit/gcs unit/gimbal unit/link unit/payload unit/protocol unit/shared unit/sim
    unit/tools unit/tracking unit/transfer unit/video
    loopback/camera loopback/gcs loopback/gimbal loopback/link loopback/payload loopback/startup
    loopback/transfer loopback/video
    conformance/protocol conformance/ecosystem e2e/system eval/tracking
    bench/gcs bench/gimbal bench/link bench/protocol bench/sim bench/tracking bench/transfer bench/uplink)
endif()
foreach(area IN LISTS areas)
  add_subdirectory(${area})
endforeach()
