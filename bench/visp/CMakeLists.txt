# The ViSP side-by-side (docs/PERFORMANCE.md): built only where ViSP is installed (Debian's
# libvisp-dev; scripts/bench.sh installs it). Not part of the default build otherwise.
find_package(VISP QUIET COMPONENTS visp_core visp_vs visp_visual_features)
if(NOT VISP_FOUND)
  message(STATUS "ViSP not found: bench/visp (vsbench_visp) not built")
  return()
endif()
message(STATUS "ViSP ${VISP_VERSION}: building bench/visp (vsbench_visp)")
add_executable(vsbench_visp visp_compare.cpp)
target_include_directories(vsbench_visp SYSTEM PRIVATE ${VISP_INCLUDE_DIRS})
target_link_libraries(vsbench_visp PRIVATE vscore ${VISP_LIBRARIES})
target_compile_definitions(vsbench_visp PRIVATE VS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
