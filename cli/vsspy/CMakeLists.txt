# vsspy: terminal view of a sweep's LCM telemetry (live, or from an lcm-logger file).
add_executable(vsspy vsspy.cpp)
target_link_libraries(vsspy PRIVATE vs_lcmtypes vscore CLI11::CLI11)
