file(GLOB VS_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
add_executable(vsbench_micro ${VS_BENCH_SOURCES})
target_link_libraries(vsbench_micro PRIVATE vscore benchmark::benchmark)
