# `cmake --install build --prefix P`: vsrun, and the package a control law built outside
# vsbench finds with find_package(vsbench) (P/lib/cmake/vsbench): the controller interface's
# headers (control/controller.h and what it includes, the plugin entry point, and the helpers
# the built-in laws use) as the INTERFACE target vsbench::controller.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(VS_PUBLIC_HEADERS
  control/controller.h control/plugin.h control/law_options.h geometry/twist.h
  control/depth_estimate.h control/interaction_matrix.h control/least_squares.h control/point_count.h
  camera/features.h
  camera/pinhole.h)
foreach(h ${VS_PUBLIC_HEADERS})
  get_filename_component(d ${h} DIRECTORY)
  install(FILES ${PROJECT_SOURCE_DIR}/core/${h}
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vsbench/${d} COMPONENT plugin_api)
endforeach()

add_library(vsbench_controller INTERFACE)
set_target_properties(vsbench_controller PROPERTIES EXPORT_NAME controller)
target_include_directories(vsbench_controller INTERFACE
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/vsbench>)
target_link_libraries(vsbench_controller INTERFACE Eigen3::Eigen)
target_compile_features(vsbench_controller INTERFACE cxx_std_17)
install(TARGETS vsbench_controller EXPORT vsbenchTargets)
install(TARGETS vsrun RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

set(VS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/vsbench)
file(STRINGS ${PROJECT_SOURCE_DIR}/core/control/plugin.h VS_ABI_LINE
     REGEX "^#define VSBENCH_PLUGIN_ABI_VERSION [0-9]+")
string(REGEX REPLACE ".* ([0-9]+)$" "\\1" VS_PLUGIN_ABI_VERSION "${VS_ABI_LINE}")
install(EXPORT vsbenchTargets NAMESPACE vsbench:: DESTINATION ${VS_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/vsbenchConfig.cmake.in
  ${PROJECT_BINARY_DIR}/vsbenchConfig.cmake INSTALL_DESTINATION ${VS_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/vsbenchConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/vsbenchConfig.cmake
              ${PROJECT_BINARY_DIR}/vsbenchConfigVersion.cmake DESTINATION ${VS_CMAKE_DIR})
