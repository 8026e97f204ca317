# GSL: the minimiser of the standard errors' model (time_average_error.cpp) and chi2 quantiles
find_package(GSL 2 REQUIRED)

# md/: the event-driven molecular-dynamics engine and its strip measurements (paper Section 2),
# scenes (TOML), runs with checkpoints, and their output files (HDF5, CSV, JSON).
# Wall laws register themselves from their own files; list new ones here.
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET GLOBAL hdf5-serial)

knudsen_add_library(md
  SOURCES
    src/scene.cpp
    src/state.cpp
    src/event_calendar.cpp
    src/engine.cpp
    src/measurements.cpp
    src/run.cpp
    src/drive.cpp
    src/results.cpp
    src/time_average_error.cpp
    # files
    src/output.cpp
    src/run_file_hdf5.cpp
    src/run_file_read.cpp
    # wall laws
    src/wall_law.cpp
    src/thermal_wall.cpp
    src/specular_wall.cpp
    src/sawtooth_wall.cpp
    src/vibrating_wall.cpp
    src/moving_wall.cpp
  DEPENDS knudsen::common
  PRIVATE_DEPENDS fmt::fmt GSL::gsl $<BUILD_INTERFACE:knudsen_toml_input> nlohmann_json::nlohmann_json PkgConfig::HDF5)
# The event loop's helpers are inline functions: keep them out of the dynamic symbol table so that
# they are called (or inlined) directly, never through the PLT. sqrt need not set errno (it never
# sees a negative argument); neither flag changes a single result.
target_compile_options(knudsen_md PRIVATE -fvisibility-inlines-hidden -fno-math-errno)
