# parallel/: the processes of a run and the messages between them (communicator.hpp). With MPI
# (KNUDSEN_MPI, on when CMake finds it) a process started by mpirun or srun joins an MPI world;
# without a launcher, or without MPI, it is a world of one rank running the same code.
set(parallel_sources src/world.cpp src/scheduler.cpp)
if(KNUDSEN_WITH_MPI)
  list(APPEND parallel_sources src/mpi_world.cpp)
endif()
knudsen_add_library(parallel SOURCES ${parallel_sources} DEPENDS knudsen::common
                    PRIVATE_DEPENDS fmt::fmt)
if(KNUDSEN_WITH_MPI)
  target_link_libraries(knudsen_parallel PRIVATE MPI::MPI_CXX)
  target_compile_definitions(knudsen_parallel PRIVATE KNUDSEN_WITH_MPI)
endif()
