# theory/: Navier–Stokes-order closures (paper Section 3) and radial distribution functions.
# Each closure and each g0 registers itself from its own file; list new files here.
knudsen_add_library(theory
  SOURCES
    src/closure.cpp
    src/radial_distribution.cpp
    # radial distribution functions at contact
    src/carnahan_starling.cpp
    src/lun_savage.cpp
    src/torquato.cpp
    # closures
    src/jenkins.cpp
    src/garzo_dufty.cpp
  DEPENDS knudsen::common
  PRIVATE_DEPENDS fmt::fmt)
