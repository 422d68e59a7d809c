# vscore: everything that is not a command line. New .cpp files under core/ are picked up
# automatically (except telemetry/, which needs generated LCM types and is its own library).
# The metric table (episode/metrics.csv) -> generated/episode/metric_table.inc and episode_t.lcm.
include(${CMAKE_CURRENT_SOURCE_DIR}/episode/metrics.cmake)

file(GLOB_RECURSE VSCORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER VSCORE_SOURCES EXCLUDE REGEX "/telemetry/")
add_library(vscore STATIC ${VSCORE_SOURCES})
target_include_directories(vscore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${VS_GENERATED_DIR})
target_compile_definitions(vscore PUBLIC VS_VERSION="${PROJECT_VERSION}")
target_link_libraries(vscore PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json
  opencv_core opencv_imgproc opencv_calib3d Ceres::ceres OpenSSL::Crypto PkgConfig::ODE
  Threads::Threads)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/telemetry/CMakeLists.txt)
  add_subdirectory(telemetry)
endif()
