include(SbmpoWarnings)
add_executable(unicycle_table1 unicycle_table1.cpp)
target_link_libraries(unicycle_table1 PRIVATE sbmpo::sbmpo)
sbmpo_set_warnings(unicycle_table1)
