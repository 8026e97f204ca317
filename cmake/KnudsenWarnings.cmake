# Warning flags and optional sanitizers for the project's own targets (not third-party code).
add_library(knudsen_warnings INTERFACE)
target_compile_options(knudsen_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                                  -Wnon-virtual-dtor -Wold-style-cast)
if(KNUDSEN_WERROR)
  target_compile_options(knudsen_warnings INTERFACE -Werror)
endif()
if(KNUDSEN_SANITIZE)
  target_compile_options(knudsen_warnings INTERFACE -fsanitize=address,undefined
                                                    -fno-omit-frame-pointer)
  target_link_options(knudsen_warnings INTERFACE -fsanitize=address,undefined)
endif()
# Inside a shared library, let calls between the library's own functions be inlined.
target_compile_options(knudsen_warnings INTERFACE -fno-semantic-interposition)

# knudsen_add_library(<name> SOURCES ... DEPENDS ...): one library per folder, headers under
# <folder>/include/knudsen/<folder>/.
function(knudsen_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  add_library(knudsen_${name} ${ARG_SOURCES})
  add_library(knudsen::${name} ALIAS knudsen_${name})
  target_include_directories(knudsen_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(knudsen_${name} PUBLIC ${ARG_DEPENDS} PRIVATE knudsen_warnings
                                                                       ${ARG_PRIVATE_DEPENDS})
endfunction()
