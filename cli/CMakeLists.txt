# cli/: the `knudsen` executable; one file per subcommand, each registering itself.
add_executable(knudsen
  main.cpp
  flux_command.cpp
  md_command.cpp)
target_link_libraries(knudsen PRIVATE knudsen::compare knudsen::md knudsen::theory knudsen::common CLI11::CLI11
                                      fmt::fmt knudsen_warnings)
