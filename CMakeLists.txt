cmake_minimum_required(VERSION 3.16)

# The version is set in one place: include/sbmpo/version.hpp.
file(READ "${CMAKE_CURRENT_SOURCE_DIR}/include/sbmpo/version.hpp" _sbmpo_version_hpp)
string(REGEX MATCH "SBMPO_VERSION_MAJOR ([0-9]+)" _ "${_sbmpo_version_hpp}")
set(_major ${CMAKE_MATCH_1})
string(REGEX MATCH "SBMPO_VERSION_MINOR ([0-9]+)" _ "${_sbmpo_version_hpp}")
set(_minor ${CMAKE_MATCH_1})
string(REGEX MATCH "SBMPO_VERSION_PATCH ([0-9]+)" _ "${_sbmpo_version_hpp}")
set(_patch ${CMAKE_MATCH_1})

project(sbmpo VERSION ${_major}.${_minor}.${_patch} LANGUAGES CXX)

if(CMAKE_VERSION VERSION_LESS 3.21)
  string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}" PROJECT_IS_TOP_LEVEL)
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES AND PROJECT_IS_TOP_LEVEL)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(CMakeDependentOption)
option(SBMPO_BUILD_TESTS "Build the sbmpo tests" ${PROJECT_IS_TOP_LEVEL})
option(SBMPO_BUILD_BENCHMARKS "Build the sbmpo benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(SBMPO_BUILD_EXAMPLES "Build the sbmpo examples" ${PROJECT_IS_TOP_LEVEL})
option(SBMPO_BUILD_FCL "Build the sbmpo::fcl obstacle target (needs fcl and ccd)" ON)
option(SBMPO_BUILD_IO "Build the sbmpo::io target: YAML scenarios, CSV/JSON outputs (needs yaml-cpp, nlohmann-json)" ON)
option(SBMPO_BUILD_CLI "Build the sbmpo-plan command-line tool (needs sbmpo::io and CLI11)" ${PROJECT_IS_TOP_LEVEL})
option(SBMPO_SANITIZE "Build tests with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
include(GNUInstallDirs)  # before the targets: their install include directory uses it

# ---- Core: header-only, Eigen only -------------------------------------------------------------
add_library(sbmpo INTERFACE)
add_library(sbmpo::sbmpo ALIAS sbmpo)
target_include_directories(sbmpo INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(sbmpo INTERFACE cxx_std_17)
target_link_libraries(sbmpo INTERFACE Eigen3::Eigen)
# The floating-point contract is part of what a plan means (sbmpo/config.hpp): no FMA
# contraction, so a plan is the same at -O0..-O3, with -march=native, and on g++ and clang++.
target_compile_options(sbmpo INTERFACE $<$<OR:$<CXX_COMPILER_ID:GNU>,$<CXX_COMPILER_ID:Clang>>:-ffp-contract=off>)
# GCC's SLP vectoriser fuses a multiply with an alternating add/subtract into FMADDSUB even with
# -ffp-contract=off (GCC 12.2: quat_multiply in attitude.hpp becomes vfmaddsub132pd under
# -march=native, so attitudes differ in the last bit and plans with them); clang does not.
target_compile_options(sbmpo INTERFACE $<$<CXX_COMPILER_ID:GNU>:-fno-tree-slp-vectorize>)

# ---- FCL obstacles: a separate INTERFACE target so the core stays Eigen-only ------------------
if(SBMPO_BUILD_FCL)
  find_package(fcl REQUIRED)
  find_package(ccd QUIET)
  add_library(sbmpo_fcl INTERFACE)
  add_library(sbmpo::fcl ALIAS sbmpo_fcl)
  set_target_properties(sbmpo_fcl PROPERTIES EXPORT_NAME fcl)
  target_link_libraries(sbmpo_fcl INTERFACE sbmpo fcl)
  if(TARGET ccd)
    target_link_libraries(sbmpo_fcl INTERFACE ccd)
  endif()
endif()

# ---- I/O: YAML scenarios into spacecraft::Problem, trajectory CSV, JSON summary, safe output
# files. Its own INTERFACE target, so flight code that links the core never sees yaml-cpp. ----
if(SBMPO_BUILD_IO)
  find_package(yaml-cpp REQUIRED)
  find_package(nlohmann_json 3.2 REQUIRED)
  add_library(sbmpo_io INTERFACE)
  add_library(sbmpo::io ALIAS sbmpo_io)
  set_target_properties(sbmpo_io PROPERTIES EXPORT_NAME io)
  # yaml-cpp 0.7 exports the plain target `yaml-cpp`.
  target_link_libraries(sbmpo_io INTERFACE sbmpo yaml-cpp nlohmann_json::nlohmann_json)
endif()

include(CMakePackageConfigHelpers)
set(SBMPO_INSTALL_TARGETS sbmpo)
if(SBMPO_BUILD_FCL)
  list(APPEND SBMPO_INSTALL_TARGETS sbmpo_fcl)
endif()
if(SBMPO_BUILD_IO)
  list(APPEND SBMPO_INSTALL_TARGETS sbmpo_io)
endif()
install(TARGETS ${SBMPO_INSTALL_TARGETS} EXPORT sbmpoTargets)
install(DIRECTORY include/sbmpo DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT sbmpoTargets NAMESPACE sbmpo:: DESTINATION ${CMAKE_INSTALL_DATADIR}/sbmpo/cmake)
configure_package_config_file(cmake/sbmpoConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/sbmpoConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_DATADIR}/sbmpo/cmake)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/sbmpoConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/sbmpoConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/sbmpoConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_DATADIR}/sbmpo/cmake)

if(SBMPO_BUILD_CLI)
  add_subdirectory(src)
endif()

# ---- Python: the `sbmpo` module (pybind11 + NumPy from Debian, for /usr/bin/python3; python/) --
# ON by default when pybind11 is found. The interpreter is /usr/bin/python3 unless
# -DPython3_EXECUTABLE says otherwise (the python3 first on PATH may lack numpy).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the sbmpo module is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
cmake_dependent_option(SBMPO_BUILD_PYTHON "Build the Python module sbmpo (needs pybind11, numpy, sbmpo::io, the CLI sources)" ON
                       "pybind11_FOUND;SBMPO_BUILD_IO;SBMPO_BUILD_CLI" OFF)

if(SBMPO_BUILD_TESTS)
  include(CTest)
  if(BUILD_TESTING)
    add_subdirectory(tests)
  endif()
endif()

if(SBMPO_BUILD_BENCHMARKS)
  if(NOT BUILD_TESTING)
    include(CTest)
  endif()
  add_subdirectory(bench)
endif()

if(SBMPO_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(SBMPO_BUILD_PYTHON)
  add_subdirectory(python)
endif()
