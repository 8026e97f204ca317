# common/: what every layer needs and no physics: user-facing errors, CSV tables, atomic files.
knudsen_add_library(common SOURCES src/csv.cpp src/atomic_file.cpp src/error.cpp
                    DEPENDS fmt::fmt)
