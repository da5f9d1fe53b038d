# The C++ two-body truth against the independent verifier's own two-body replay
# (scripts/verify/sbmpo_verifier/two_body.py): write_truth_runs flies three flights into the
# build folder (a fixture), and the Python test replays each and holds it to the tolerances in
# the flight's JSON. Release build only (Python: nothing to sanitize).
add_executable(write_truth_runs write_truth_runs.cpp)
target_link_libraries(write_truth_runs PRIVATE sbmpo::sbmpo)
sbmpo_set_warnings(write_truth_runs)
set(_runs ${CMAKE_CURRENT_BINARY_DIR}/truth-runs)
add_test(NAME truth_runs_write COMMAND ${CMAKE_COMMAND} -E make_directory ${_runs})
add_test(NAME truth_runs_fly COMMAND write_truth_runs ${_runs})
set_tests_properties(truth_runs_write PROPERTIES FIXTURES_SETUP truth_runs_dir LABELS unit)
set_tests_properties(truth_runs_fly PROPERTIES FIXTURES_REQUIRED truth_runs_dir FIXTURES_SETUP truth_runs LABELS unit)
add_test(NAME verify_truth_replay
         COMMAND /usr/bin/python3 -m unittest -v tests.test_truth_replay
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/scripts/verify)
set_tests_properties(verify_truth_replay PROPERTIES FIXTURES_REQUIRED truth_runs LABELS unit TIMEOUT 300
                     ENVIRONMENT SBMPO_TRUTH_RUNS=${_runs})
