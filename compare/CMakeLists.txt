# compare/: theory against measured profiles — the theory's heat flux from measured ν and T, its
# error, the Knudsen-layer thickness at each wall, and MD against the BVP.
knudsen_add_library(compare
  SOURCES src/profile_flux.cpp src/knudsen_layer.cpp src/profile_source.cpp
          src/reduced_domain.cpp
  DEPENDS knudsen::theory knudsen::common
  PRIVATE_DEPENDS fmt::fmt)
