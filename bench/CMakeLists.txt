# Benchmarks (see bench/RESULTS.md for what they measured and the commands).
#   - Google Benchmark microbenchmarks, registered with CTest under the label `bench`:
#       ctest -L bench
#   - scaling: planning time and node count vs obstacles, distance and samples (needs sbmpo::fcl)
#   - compare: sbmpo against OMPL on the same problems (needs OMPL; Debian's libompl-dev)
#   - fuel_transfers: minimum-fuel plans under HCW against the two-impulse CW transfer
include(SbmpoWarnings)

set(SBMPO_HAVE_SPACECRAFT ON)
set(SBMPO_HAVE_RENDEZVOUS OFF)
if(TARGET sbmpo::fcl)
  set(SBMPO_HAVE_RENDEZVOUS ON)
endif()

# Helper: a bench program with the project's warnings, optimised even in Debug trees' absence of
# a build type (the top-level default is Release).
function(sbmpo_bench_exe name)
  cmake_parse_arguments(A "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE sbmpo::sbmpo ${A_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE SBMPO_BENCH_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
                                             SBMPO_BENCH_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  sbmpo_set_warnings(${name})
endfunction()

# ---- microbenchmarks ---------------------------------------------------------------------------
find_package(benchmark QUIET)
if(benchmark_FOUND)
  set(_bench_targets bench_core)
  sbmpo_bench_exe(bench_core SOURCES bench_core.cpp LIBS benchmark::benchmark)
  if(SBMPO_HAVE_SPACECRAFT)
    sbmpo_bench_exe(bench_spacecraft SOURCES bench_spacecraft.cpp LIBS benchmark::benchmark)
    list(APPEND _bench_targets bench_spacecraft)
    # connection attempts in free space and under HCW, side by side (issue 19)
    sbmpo_bench_exe(bench_orbit SOURCES bench_orbit.cpp LIBS benchmark::benchmark)
    list(APPEND _bench_targets bench_orbit)
  else()
    message(STATUS "sbmpo bench: spacecraft headers missing, bench_spacecraft skipped")
  endif()
  sbmpo_bench_exe(bench_truth SOURCES bench_truth.cpp LIBS benchmark::benchmark)  # issue 21
  list(APPEND _bench_targets bench_truth)
  if(SBMPO_HAVE_RENDEZVOUS)
    sbmpo_bench_exe(bench_fcl SOURCES bench_fcl.cpp LIBS benchmark::benchmark sbmpo::fcl)
    list(APPEND _bench_targets bench_fcl)
  else()
    message(STATUS "sbmpo bench: FCL environment or rendezvous facade missing, bench_fcl skipped")
  endif()
  foreach(t ${_bench_targets})
    # Google Benchmark 1.7 takes the minimum time as a plain number of seconds.
    add_test(NAME ${t} COMMAND ${t} --benchmark_min_time=0.05)
    set_tests_properties(${t} PROPERTIES LABELS bench TIMEOUT 120)
  endforeach()
else()
  message(STATUS "sbmpo bench: Google Benchmark not found (Debian: libbenchmark-dev), microbenchmarks skipped")
endif()

# ---- scaling sweep (no OMPL needed) ------------------------------------------------------------
if(SBMPO_HAVE_RENDEZVOUS)
  sbmpo_bench_exe(scaling SOURCES scaling.cpp bench_report.cpp LIBS sbmpo::fcl)
  add_test(NAME bench_scaling_quick
           COMMAND scaling --quick --no-results --outdir ${CMAKE_CURRENT_BINARY_DIR}/scaling-quick)
  set_tests_properties(bench_scaling_quick PROPERTIES LABELS bench TIMEOUT 120)
endif()

# ---- the spacecraft issue's targets, measured in one run (no OMPL needed) ----------------------
if(SBMPO_HAVE_RENDEZVOUS)
  sbmpo_bench_exe(targets SOURCES targets.cpp bench_report.cpp LIBS sbmpo::fcl)
  add_test(NAME bench_targets_quick COMMAND targets --repeats 1 --layouts 3 --no-results)
  set_tests_properties(bench_targets_quick PROPERTIES LABELS bench TIMEOUT 180)
endif()

# ---- minimum-fuel plans under HCW against the two-impulse CW transfer (core only) ---------------
#   fuel_transfers [--altitude-km 400] [--seed 1] [--patience 300]   (prints a Markdown table)
if(SBMPO_HAVE_SPACECRAFT)
  sbmpo_bench_exe(fuel_transfers SOURCES fuel_transfers.cpp)
  # the clutter layouts of paper (b) for bench/orbit_targets.py (issue 19's targets)
  sbmpo_bench_exe(orbit_layouts SOURCES orbit_layouts.cpp)
endif()

# ---- sbmpo against OMPL ------------------------------------------------------------------------
find_package(ompl QUIET CONFIG)
if(ompl_FOUND OR OMPL_FOUND)
  # Debian's omplConfig.cmake lists the Boost development symlinks (libboost_*.so), which are
  # absent when only the runtime libraries are installed. libompl.so already links what it needs,
  # so keep only the entries that exist (and plain names such as `ode` that the linker resolves).
  set(SBMPO_OMPL_LIBS "")
  foreach(_lib ${OMPL_LIBRARIES})
    if(NOT IS_ABSOLUTE "${_lib}" OR EXISTS "${_lib}")
      list(APPEND SBMPO_OMPL_LIBS "${_lib}")
    endif()
  endforeach()
  sbmpo_bench_exe(compare SOURCES compare.cpp bench_report.cpp LIBS ${SBMPO_OMPL_LIBS})
  # OMPL's headers are third-party: include them as system headers so -Wshadow stays ours.
  target_include_directories(compare SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  if(SBMPO_HAVE_RENDEZVOUS)
    target_link_libraries(compare PRIVATE sbmpo::fcl)
    target_compile_definitions(compare PRIVATE SBMPO_BENCH_RENDEZVOUS=1)
  endif()
  message(STATUS "sbmpo bench: OMPL ${OMPL_VERSION} found, building bench/compare")
else()
  message(STATUS "sbmpo bench: OMPL not found (Debian: libompl-dev), bench/compare not built")
endif()

# ---- experiment driver for the sampled search alone (no OMPL) ----------------------------------
if(SBMPO_HAVE_RENDEZVOUS)
  sbmpo_bench_exe(search_alone SOURCES search_alone.cpp LIBS sbmpo::fcl)
endif()

# ---- scenario families (issue 10 section 6): bench/families.py drives sbmpo-plan and the verifier --
#   /usr/bin/python3 bench/families.py [--budget 3] [--update-results]   (see bench/RESULTS.md)
# The quick run: the first instance of six families, connection on, into BUILD/families-quick.
# The generator check is a plain test: the shipped YAML is what the seed generates.
if(EXISTS /usr/bin/python3)
  add_test(NAME families_generator_check
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/gen_families.py --check
                   --out ${PROJECT_SOURCE_DIR}/examples/families)
  set_tests_properties(families_generator_check PROPERTIES TIMEOUT 60)
  add_test(NAME families_lower_bounds COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_families_bounds.py)
  set_tests_properties(families_lower_bounds PROPERTIES TIMEOUT 60)
  if(TARGET sbmpo-plan)
    add_test(NAME bench_families_quick
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/families.py --build ${PROJECT_BINARY_DIR} --cli $<TARGET_FILE:sbmpo-plan>
                     --outdir ${CMAKE_CURRENT_BINARY_DIR}/families-quick --instances 1 --modes on --no-extras
                     --families spheres_min_time,wall_off_line,station_behind,tunnel,rotated_goal,hcw_min_time)
    set_tests_properties(bench_families_quick PROPERTIES LABELS bench TIMEOUT 120)
  endif()
endif()

# ---- the docking-approach family (issue 12), a short run: 4 random V-bar / R-bar scenarios ----
#   full run: /usr/bin/python3 bench/approach_family.py --cli build/src/sbmpo-plan --out build/bench/approach_family -n 30
if(TARGET sbmpo-plan)
  add_test(NAME bench_approach_family_quick
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/approach_family.py --cli $<TARGET_FILE:sbmpo-plan>
                   --out ${CMAKE_CURRENT_BINARY_DIR}/approach-family-quick -n 4 --require-solved 4)
  set_tests_properties(bench_approach_family_quick PROPERTIES LABELS bench TIMEOUT 600)
endif()

# ---- closed loop: replan latency, warm start against cold, on the same states -----------------
if(TARGET sbmpo::io)
  sbmpo_bench_exe(replan_latency SOURCES replan_latency.cpp LIBS sbmpo::io)
endif()

# ---- the truth models (issue 21): HCW against the two-body truth, PWM on the shipped plans ------
#   truth_divergence [--altitude-km 400] [--out FILE]              (prints a Markdown table)
#   pwm_plans SCENARIO.yaml PLAN.csv ... [--period-s 1]            (needs sbmpo::io)
if(SBMPO_HAVE_SPACECRAFT)
  sbmpo_bench_exe(truth_divergence SOURCES truth_divergence.cpp)
endif()
if(TARGET sbmpo::io)
  sbmpo_bench_exe(pwm_plans SOURCES pwm_plans.cpp LIBS sbmpo::io)
endif()
