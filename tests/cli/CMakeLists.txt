# CLI tests. test_scenario_parser links sbmpo::io directly (the reader and the writers);
# test_cli_errors, test_cli_files and test_cli_roundtrip run the sbmpo-plan binary (its path is
# passed as SBMPO_PLAN_EXE).
if(NOT TARGET sbmpo-plan)
  return()
endif()

foreach(name test_scenario_parser test_cli_errors test_cli_files test_cli_roundtrip test_cli_closed_loop
        test_cli_output_plan)
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
    continue()
  endif()
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE sbmpo::io GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SBMPO_PLAN_EXE="$<TARGET_FILE:sbmpo-plan>"
    SBMPO_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples/scenarios"
    SBMPO_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
  add_dependencies(${name} sbmpo-plan)
  sbmpo_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)
endforeach()
