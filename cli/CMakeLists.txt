# cli/: the `knudsen` executable; one file per subcommand, each registering itself.
add_executable(knudsen
  main.cpp
  bvp_command.cpp
  combine_command.cpp
  flux_command.cpp
  layer_command.cpp
  profile_options.cpp
  compare_command.cpp
  md_command.cpp
  ranks.cpp
  replicas.cpp
  run_driver.cpp
  study_command.cpp
  study_file.cpp)
target_link_libraries(knudsen PRIVATE knudsen::conduction knudsen::compare knudsen::md
                                      knudsen::parallel knudsen::theory knudsen::common CLI11::CLI11 fmt::fmt
                                      nlohmann_json::nlohmann_json knudsen_toml_input knudsen_warnings)
# bin/knudsen finds the project's libraries in lib/ relative to itself.
file(RELATIVE_PATH knudsen_bin_to_lib ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set_target_properties(knudsen PROPERTIES INSTALL_RPATH "$ORIGIN/${knudsen_bin_to_lib}")
install(TARGETS knudsen RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
# The study's figure script, embedded as compare's is (cli/plot_study.py; /usr/bin/python3 with
# matplotlib at run time).
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/plot_study.py KNUDSEN_PLOT_STUDY_PY)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/plot_study.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/plot_study.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS plot_study.py)
target_include_directories(knudsen PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
