# sbmpo-plan: the command-line planner on YAML scenarios. Reading and writing are the sbmpo::io
# headers (include/sbmpo/io/); src/ is the application: arguments, steps, batch, progress, plot.
find_package(Threads REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
include(SbmpoWarnings)

add_executable(sbmpo-plan main.cpp single.cpp batch.cpp campaign.cpp plan_step.cpp stderr_lines.cpp plot.cpp
               merge.cpp)
target_include_directories(sbmpo-plan PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sbmpo-plan PRIVATE sbmpo::io CLI11::CLI11 Threads::Threads)
# Where --plot looks for scripts/plot_trajectory.py: the source tree, then the install prefix.
target_compile_definitions(sbmpo-plan PRIVATE
  SBMPO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SBMPO_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}/sbmpo")
sbmpo_set_warnings(sbmpo-plan)

install(TARGETS sbmpo-plan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/scripts/plot_trajectory.py ${PROJECT_SOURCE_DIR}/scripts/plot_closed_loop.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/sbmpo/scripts)
