# The cost of a Python law per iteration (docs/PERFORMANCE.md, "Python laws").
add_executable(vsbench_python bench_python_law.cpp)
target_link_libraries(vsbench_python PRIVATE vscore vspython benchmark::benchmark)
target_include_directories(vsbench_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(vsbench_python PRIVATE VS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
