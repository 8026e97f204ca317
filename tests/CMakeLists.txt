# tests/: doctest unit tests (one executable per library) and end-to-end CLI tests, all under CTest.
include(doctest)

function(knudsen_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} main.cpp ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE doctest::doctest knudsen_warnings ${ARG_DEPENDS})
  doctest_discover_tests(${name} ADD_LABELS 1 PROPERTIES TIMEOUT 600)
endfunction()

knudsen_add_test(test_common SOURCES common/test_csv.cpp common/test_atomic_file.cpp
                 DEPENDS knudsen::common)
knudsen_add_test(test_parallel SOURCES parallel/test_scheduler.cpp DEPENDS knudsen::parallel)
knudsen_add_test(test_theory SOURCES theory/test_radial_distribution.cpp theory/test_closures.cpp
                 DEPENDS knudsen::theory)
knudsen_add_test(test_compare SOURCES compare/test_profile_flux.cpp compare/test_knudsen_layer.cpp
                 compare/test_reduced_domain.cpp compare/test_combine.cpp
                 compare/test_profile_source.cpp compare/test_lammps_chunk.cpp
                 compare/test_jump_fit.cpp
                 compare/test_change_point.cpp
                 DEPENDS knudsen::compare knudsen::common)
target_compile_definitions(test_compare PRIVATE KNUDSEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
find_package(SUNDIALS 6 REQUIRED)  # test_serial_vector compares with SUNDIALS' own operations
knudsen_add_test(test_bvp SOURCES bvp/test_scheme_and_mesh.cpp bvp/test_standard_problems.cpp
                          bvp/test_multiple_shooting.cpp bvp/test_serial_vector.cpp
                          bvp/test_band_lu.cpp
                 DEPENDS knudsen::bvp SUNDIALS::nvecserial_shared)
knudsen_add_test(test_conduction SOURCES bvp/test_conduction.cpp bvp/test_conduction_jump.cpp
                                         bvp/test_conduction_sweep.cpp
                 DEPENDS knudsen::conduction)
# md: unit tests, then the physics validations (each short; statistics chosen in each file)
knudsen_add_test(test_md
                 SOURCES md/test_scene.cpp md/test_calendar.cpp md/test_strips.cpp md/test_kinematics.cpp
                         md/test_thermal_wall.cpp md/test_collision_rule.cpp md/test_output.cpp
                         md/test_resume.cpp md/test_collapse.cpp md/test_renumber.cpp
                         md/test_prefetch.cpp md/test_time_average_error.cpp
                 DEPENDS knudsen::md PkgConfig::HDF5 nlohmann_json::nlohmann_json fmt::fmt)
knudsen_add_test(test_md_physics
                 SOURCES md/test_elastic_box.cpp md/test_walls.cpp md/test_cooling.cpp md/test_gravity.cpp
                         md/test_vibrating_wall.cpp
                 DEPENDS knudsen::md knudsen::theory fmt::fmt)

# End-to-end: the knudsen executable on files, checked by a shell script.
add_test(NAME cli_flux COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_flux.sh $<TARGET_FILE:knudsen>
                               ${PROJECT_SOURCE_DIR})
add_test(NAME cli_layer COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_layer.sh $<TARGET_FILE:knudsen>
                                ${PROJECT_SOURCE_DIR})
add_test(NAME cli_bvp COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_bvp.sh $<TARGET_FILE:knudsen>)
add_test(NAME cli_md COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_md.sh $<TARGET_FILE:knudsen>)
set_tests_properties(cli_md PROPERTIES TIMEOUT 300)
target_compile_definitions(test_md PRIVATE KNUDSEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME cli_compare COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_compare.sh
                                  $<TARGET_FILE:knudsen> ${PROJECT_SOURCE_DIR})
add_test(NAME examples_reproduce COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/examples/test_reproduce.sh
                                         $<TARGET_FILE:knudsen> ${PROJECT_SOURCE_DIR})
# reproduce.py's statistics (examples/paper/paper_stats.py) on synthetic data with known answers;
# Debian's python3 (numpy, scipy), as reproduce.py itself
add_test(NAME examples_paper_stats
         COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
                 ${CMAKE_CURRENT_SOURCE_DIR}/examples/test_paper_stats.py)
set_tests_properties(examples_paper_stats PROPERTIES
                     ENVIRONMENT "KNUDSEN_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
add_test(NAME cli_combine COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_combine.sh
                                  $<TARGET_FILE:knudsen> ${PROJECT_SOURCE_DIR})

# Install to a temporary prefix, move it, and build and run examples/consumer against it.
add_test(NAME install_consumer
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CXX_COMPILER} "${CMAKE_CXX_COMPILER_LAUNCHER}"
                 "$<$<BOOL:${KNUDSEN_PYTHON}>:${KNUDSEN_PYTHON_INSTALL_DIR}>" "${Python_EXECUTABLE}")
set_tests_properties(install_consumer PROPERTIES TIMEOUT 300)
add_test(NAME cli_replicas COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_replicas.sh
                                   $<TARGET_FILE:knudsen> ${PROJECT_SOURCE_DIR} ${KNUDSEN_WITH_MPI})
set_tests_properties(cli_replicas PROPERTIES TIMEOUT 300)
add_test(NAME cli_input COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_input.sh
                                $<TARGET_FILE:knudsen> ${PROJECT_SOURCE_DIR})
add_test(NAME cli_lammps COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_lammps.sh
                                 $<TARGET_FILE:knudsen> ${PROJECT_SOURCE_DIR})

# The Python module (python/): pytest, one test per file, against the knudsen executable and the
# closure values and the map of the C++ library (closure_reference, grid_reference).
if(KNUDSEN_PYTHON)
  add_executable(closure_reference python/closure_reference.cpp)
  target_link_libraries(closure_reference PRIVATE knudsen::theory fmt::fmt knudsen_warnings)
  add_executable(grid_reference python/grid_reference.cpp)
  target_link_libraries(grid_reference PRIVATE knudsen::conduction fmt::fmt knudsen_warnings)
  foreach(part closure bvp compare md)
    add_test(NAME python_${part}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${part}.py
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python_${part} PROPERTIES
      TIMEOUT 300
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;KNUDSEN_EXE=$<TARGET_FILE:knudsen>;KNUDSEN_SOURCE_DIR=${PROJECT_SOURCE_DIR};KNUDSEN_CLOSURE_REFERENCE=$<TARGET_FILE:closure_reference>;KNUDSEN_GRID_REFERENCE=$<TARGET_FILE:grid_reference>")
  endforeach()
endif()
if(KNUDSEN_PYTHON)
  # examples/python: the worked example of docs/python.md (which shows the file as it is) and a
  # small parameter map
  add_test(NAME examples_python
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/examples/test_python_examples.sh
                   ${Python_EXECUTABLE} ${PROJECT_BINARY_DIR}/python ${PROJECT_SOURCE_DIR})
  set_tests_properties(examples_python PROPERTIES TIMEOUT 300)
endif()
add_test(NAME cli_study COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_study.sh
                                $<TARGET_FILE:knudsen> ${PROJECT_SOURCE_DIR} ${KNUDSEN_WITH_MPI})
set_tests_properties(cli_study PROPERTIES TIMEOUT 600)  # ~2.5 min on 2 free cores, 5 at load 10
