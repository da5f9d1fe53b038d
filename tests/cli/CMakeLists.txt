# CLI tests. test_scenario_parser links the parser library directly; test_cli_errors and
# test_cli_roundtrip run the sbmpo-plan binary (its path is passed as SBMPO_PLAN_EXE).
if(NOT TARGET sbmpo-plan)
  return()
endif()

foreach(name test_scenario_parser test_cli_errors test_cli_roundtrip)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE sbmpo_cli_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SBMPO_PLAN_EXE="$<TARGET_FILE:sbmpo-plan>"
    SBMPO_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples/scenarios")
  add_dependencies(${name} sbmpo-plan)
  sbmpo_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)
endforeach()
