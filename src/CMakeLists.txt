# sbmpo-plan: the command-line planner on YAML scenarios. Kept out of the header-only core:
# yaml-cpp and the process/file plumbing are CLI dependencies only.
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
include(SbmpoWarnings)

# The scenario parser and output writers, shared by the tool and its tests.
add_library(sbmpo_cli_core STATIC scenario.cpp output.cpp run.cpp)
target_include_directories(sbmpo_cli_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sbmpo_cli_core PUBLIC sbmpo::sbmpo yaml-cpp Threads::Threads)
if(TARGET sbmpo::fcl)
  target_link_libraries(sbmpo_cli_core PUBLIC sbmpo::fcl)
  target_compile_definitions(sbmpo_cli_core PUBLIC SBMPO_CLI_HAVE_FCL=1)
endif()
target_compile_features(sbmpo_cli_core PUBLIC cxx_std_17)
sbmpo_set_warnings(sbmpo_cli_core)

add_executable(sbmpo-plan main.cpp)
target_link_libraries(sbmpo-plan PRIVATE sbmpo_cli_core)
# Where --plot looks for scripts/plot_trajectory.py: the source tree, then the install prefix.
target_compile_definitions(sbmpo-plan PRIVATE
  SBMPO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SBMPO_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}/sbmpo")
sbmpo_set_warnings(sbmpo-plan)

install(TARGETS sbmpo-plan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/scripts/plot_trajectory.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/sbmpo/scripts)
