# compare/: theory against measured profiles — the theory's heat flux from measured ν and T, its
# error, the Knudsen-layer thickness at each wall, and MD against the BVP.
# GSL: the nonlinear least squares of the temperature-jump fit (jump_fit.cpp); the change-point
# detector's Brent minimiser and chi-squared quantiles (change_point.cpp), with Eigen's
# eigensolver, QR and LDLT for its whitened fits.
find_package(GSL 2 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
knudsen_add_library(compare
  SOURCES src/profile_flux.cpp src/knudsen_layer.cpp src/change_point.cpp src/profile_source.cpp
          src/profile_units.cpp src/lammps_chunk.cpp src/reduced_domain.cpp src/md_vs_bvp.cpp
          src/jump_fit.cpp src/combine.cpp src/layer_report.cpp src/flux_report.cpp
  DEPENDS knudsen::conduction knudsen::md knudsen::theory knudsen::common nlohmann_json::nlohmann_json
  PRIVATE_DEPENDS fmt::fmt GSL::gsl Eigen3::Eigen)

# The figure script, embedded in the executable so that `knudsen compare` works wherever it is
# copied (it needs /usr/bin/python3 with matplotlib at run time, from Debian's python3-matplotlib).
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/plot_report.py KNUDSEN_PLOT_REPORT_PY)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/plot_report.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/knudsen/compare/plot_report.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS plot_report.py)
# (a header of the build tree only: the CLI's, not installed)
target_include_directories(knudsen_compare PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>)
