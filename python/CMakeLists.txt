# The Python module `sbmpo` (issue 24): a pybind11 extension `sbmpo._core` that binds the library
# (the YAML reader, the planner facade, the closed loop, the campaign summary) and the pure-Python
# package python/sbmpo/ around it. Both land in ${CMAKE_BINARY_DIR}/python/sbmpo, so
# PYTHONPATH=${CMAKE_BINARY_DIR}/python makes `import sbmpo` work from the build tree.
find_package(Threads REQUIRED)
include(SbmpoWarnings)

set(SBMPO_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
pybind11_add_module(sbmpo_python MODULE NO_EXTRAS
  src/module.cpp src/problem_bind.cpp src/closed_loop_bind.cpp src/replanner_bind.cpp
  ${PROJECT_SOURCE_DIR}/src/plan_step.cpp ${PROJECT_SOURCE_DIR}/src/stderr_lines.cpp)
target_include_directories(sbmpo_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(sbmpo_python PRIVATE sbmpo::io Threads::Threads)
set_target_properties(sbmpo_python PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${SBMPO_PYTHON_DIR}/sbmpo CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_definitions(sbmpo_python PRIVATE SBMPO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
sbmpo_set_warnings(sbmpo_python)

# The pure-Python part, copied beside the extension at build time (edits are picked up by a build).
file(GLOB _sbmpo_py CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sbmpo/*.py ${CMAKE_CURRENT_SOURCE_DIR}/sbmpo/*.pyi
     ${CMAKE_CURRENT_SOURCE_DIR}/sbmpo/py.typed)
set(_sbmpo_py_out)
foreach(f ${_sbmpo_py})
  get_filename_component(n ${f} NAME)
  add_custom_command(OUTPUT ${SBMPO_PYTHON_DIR}/sbmpo/${n}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${SBMPO_PYTHON_DIR}/sbmpo/${n}
    DEPENDS ${f} VERBATIM)
  list(APPEND _sbmpo_py_out ${SBMPO_PYTHON_DIR}/sbmpo/${n})
endforeach()
add_custom_target(sbmpo_python_files ALL DEPENDS ${_sbmpo_py_out})
add_dependencies(sbmpo_python sbmpo_python_files)

# pytest suites (tests/python), label python, one ctest test per file so each stays short.
if(SBMPO_BUILD_TESTS AND BUILD_TESTING)
  file(GLOB _sbmpo_py_tests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/python/test_*.py)
  foreach(t ${_sbmpo_py_tests})
    get_filename_component(n ${t} NAME_WE)
    add_test(NAME python_${n}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python_${n} PROPERTIES LABELS python TIMEOUT 120
      ENVIRONMENT "PYTHONPATH=${SBMPO_PYTHON_DIR};SBMPO_PLAN=$<TARGET_FILE:sbmpo-plan>;SBMPO_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
endif()
