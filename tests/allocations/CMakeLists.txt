# Heap allocations per servo iteration: its own executable, as it replaces the C library's
# allocation functions to count them (servo_allocations_test.cpp).
add_executable(vs_allocation_tests servo_allocations_test.cpp)
target_link_libraries(vs_allocation_tests PRIVATE vscore GTest::gtest_main)
gtest_discover_tests(vs_allocation_tests DISCOVERY_TIMEOUT 60)
