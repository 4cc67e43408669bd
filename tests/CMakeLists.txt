# Tests mirror the folders (STYLE.md 13): tests/<tier>/<area>/CMakeLists.txt, each declaring its
# executables with skytrack_test(... LABELS <tier>). Tiers: unit loopback conformance fuzz e2e eval.
find_package(GTest REQUIRED)
include(GoogleTest)

if(NOT SKYTRACK_FUZZ)
  add_subdirectory(support)
endif()

set(tiers unit loopback conformance e2e eval bench)
if(SKYTRACK_FUZZ)
  set(tiers fuzz)
endif()
foreach(tier IN LISTS tiers)
  file(GLOB areas LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/${tier}/*)
  foreach(area IN LISTS areas)
    if(IS_DIRECTORY ${area} AND EXISTS ${area}/CMakeLists.txt)
      add_subdirectory(${area})
    endif()
  endforeach()
endforeach()
