find_package(GTest REQUIRED)
include(GoogleTest)
include(SbmpoWarnings)

# One executable per test source. Folders map to the targets the tests need:
#   core/       sbmpo::sbmpo only (Eigen)        spacecraft/  sbmpo::sbmpo only
#   constraints/ sbmpo::sbmpo only (obstacles)   fcl/         sbmpo::fcl (FCL as the reference)
#   cli/        the sbmpo-plan binary            slow/        label `slow` instead of `unit`
function(sbmpo_add_gtest src)
  cmake_parse_arguments(A "" "LABEL" "LIBS" ${ARGN})
  if(NOT A_LABEL)
    set(A_LABEL unit)
  endif()
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE sbmpo::sbmpo GTest::gtest GTest::gtest_main ${A_LIBS})
  sbmpo_set_warnings(${name})
  if(SBMPO_SANITIZE)
    target_compile_options(${name} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                           -fno-sanitize-recover=all)
    target_link_options(${name} PRIVATE -fsanitize=address,undefined)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${A_LABEL})
endfunction()

file(GLOB SBMPO_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
file(GLOB SBMPO_SC_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/spacecraft/*.cpp)
file(GLOB SBMPO_CONSTRAINT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/constraints/*.cpp)
file(GLOB SBMPO_SIM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp)  # the truth models (sim/)
file(GLOB SBMPO_BOUNDS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bounds/*.cpp)  # library limits
file(GLOB SBMPO_FLIGHT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/flight/*.cpp)  # guidance (flight/)
# The sanitizer build (CI) leaves out the pure-arithmetic suites (closed forms, heuristic
# bounds), which the Release build runs: memory errors live in the planner, the checkers, the
# connector and the buffers, and the sanitizer build must stay short.
set(SBMPO_NOT_SANITIZED test_cw_closed_form test_heuristic_backward test_heuristic_consistency
    test_sc_heuristics_1d test_sc_heuristics_3d test_sc_goal_costs)
foreach(t ${SBMPO_CORE_TESTS} ${SBMPO_SC_TESTS} ${SBMPO_CONSTRAINT_TESTS} ${SBMPO_SIM_TESTS}
        ${SBMPO_BOUNDS_TESTS} ${SBMPO_FLIGHT_TESTS})
  get_filename_component(_name ${t} NAME_WE)
  if(SBMPO_SANITIZE AND _name IN_LIST SBMPO_NOT_SANITIZED)
    continue()
  endif()
  sbmpo_add_gtest(${t})
endforeach()

# Long property tests (100 000 random cases and more), each TEST one ctest test labelled `slow`:
#   ctest -L slow        (ctest -L unit leaves them out)
file(GLOB SBMPO_SLOW_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/slow/*.cpp)
if(SBMPO_SANITIZE)
  set(SBMPO_SLOW_TESTS "")  # run in the Release build only
endif()
foreach(t ${SBMPO_SLOW_TESTS})
  sbmpo_add_gtest(${t} LABEL slow)
endforeach()

# The core compiled with -fno-exceptions, as flight software builds it (Release build only).
if(NOT SBMPO_SANITIZE)
add_executable(core_no_exceptions noexcept/core_no_exceptions.cpp)
target_link_libraries(core_no_exceptions PRIVATE sbmpo::sbmpo)
target_compile_options(core_no_exceptions PRIVATE -fno-exceptions)
sbmpo_set_warnings(core_no_exceptions)
add_test(NAME core_no_exceptions COMMAND core_no_exceptions)
set_tests_properties(core_no_exceptions PROPERTIES LABELS unit)
endif()

if(SBMPO_BUILD_FCL)
  file(GLOB SBMPO_FCL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fcl/*.cpp)
  foreach(t ${SBMPO_FCL_TESTS})
    sbmpo_add_gtest(${t} LIBS sbmpo::fcl)
  endforeach()
endif()

if(SBMPO_BUILD_CLI AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()
if(SBMPO_BUILD_CLI AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/flight/cli/CMakeLists.txt)
  add_subdirectory(flight/cli)
endif()

# The independent trajectory verifier (scripts/verify, Python, stdlib unittest + numpy/PyYAML).
if(NOT SBMPO_SANITIZE)  # Python: nothing to sanitize
add_test(NAME verify_unit
         COMMAND /usr/bin/python3 -m unittest discover -s ${PROJECT_SOURCE_DIR}/scripts/verify/tests
                 -t ${PROJECT_SOURCE_DIR}/scripts/verify)
set_tests_properties(verify_unit PROPERTIES LABELS unit TIMEOUT 300)
endif()

# The two-body truth against the verifier's own replay (tests/sim/replay; Release build only).
if(NOT SBMPO_SANITIZE)
  add_subdirectory(sim/replay)
endif()

# Every public header compiles alone (a build-time check; the sanitizer build leaves it out).
if(NOT SBMPO_SANITIZE)
  add_subdirectory(headers)
endif()

# Plan hashes for the floating-point contract check in CI (built with and without -march=native).
if(NOT SBMPO_SANITIZE)
  add_executable(plan_hashes fp/plan_hashes.cpp)
  target_link_libraries(plan_hashes PRIVATE sbmpo::sbmpo)
  sbmpo_set_warnings(plan_hashes)
endif()
