# common/: what every layer needs and no physics: user-facing errors, CSV tables, atomic files.
knudsen_add_library(common SOURCES src/csv.cpp src/atomic_file.cpp src/error.cpp src/range.cpp
                    PRIVATE_DEPENDS fmt::fmt)
# knudsen/common/version.hpp, generated from the project's version and installed with the headers.
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/knudsen/common/version.hpp
               @ONLY)
target_include_directories(knudsen_common
                           PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/knudsen/common/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/knudsen/common COMPONENT development)
# knudsen/common/toml_input.hpp: reading TOML input files with errors that name the file, line and
# key, for md's scenes and cli's studies alike. Header-only and internal: not installed, so the
# installed headers need no toml++.
add_library(knudsen_toml_input INTERFACE)
target_include_directories(knudsen_toml_input
                           INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/internal>)
target_link_libraries(knudsen_toml_input INTERFACE tomlplusplus::tomlplusplus fmt::fmt knudsen_common)
