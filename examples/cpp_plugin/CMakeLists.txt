# A control law built outside vsbench, against its installed package:
#   cmake --install <vsbench build> --prefix <prefix>
#   cmake -S examples/cpp_plugin -B build-plugin -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-plugin
#   vsrun examples/cpp_plugin/ibvs_velocity_limit.yaml
cmake_minimum_required(VERSION 3.22)
project(ibvs_velocity_limit LANGUAGES CXX)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(vsbench 0.1 REQUIRED)

add_library(ibvs_velocity_limit MODULE ibvs_velocity_limit.cpp)
target_link_libraries(ibvs_velocity_limit PRIVATE vsbench::controller)
