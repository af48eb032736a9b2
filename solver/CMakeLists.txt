# The solver library: every module under solver/ except the command-line front end.
file(GLOB_RECURSE INCHM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER INCHM_SOURCES EXCLUDE REGEX ".*/app/.*")

add_library(inchm_core STATIC ${INCHM_SOURCES})
target_include_directories(inchm_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(inchm_core SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(inchm_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX tomlplusplus::tomlplusplus hwy::hwy
                      ${HDF5_C_LIBRARIES})
target_compile_definitions(inchm_core PUBLIC INCHM_VERSION="${PROJECT_VERSION}")
target_include_directories(inchm_core PUBLIC ${INCHM_GENERATED_DIR})
add_dependencies(inchm_core inchm_revision)

add_executable(inchm app/main.cpp)
target_link_libraries(inchm PRIVATE inchm_core)

# Distributed memory (docs/mpi.md): -DINCHM_MPI=ON builds the same solver against OpenMPI;
# `mpirun -np R build-mpi/bin/inchm run SCENE`. Off by default: the serial build links no MPI.
if(INCHM_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_link_libraries(inchm_core PUBLIC MPI::MPI_CXX)
  target_compile_definitions(inchm_core PUBLIC INCHM_HAVE_MPI)
  if(HDF5_IS_PARALLEL)
    target_compile_definitions(inchm_core PUBLIC INCHM_PARALLEL_HDF5)
  else()
    message(WARNING "INCHM_MPI without a parallel HDF5 (libhdf5-openmpi-dev): snapshots are gathered to the root")
  endif()
endif()
