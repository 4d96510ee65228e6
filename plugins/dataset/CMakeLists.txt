# job.dataset: grasps on thousands of objects, resumable, over MPI ranks or shards.
# It drives job.synthesis (linked from its static library); MPI (Debian's libopenmpi-dev)
# only when found.
find_package(Threads REQUIRED)
dexwrench_add_plugin(NAME dataset REGISTER register_dataset
                     SOURCES dataset_job.cc npz.cc workers.cc register.cc
                     LIBS dw_synthesis OpenMP::OpenMP_CXX Threads::Threads)
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  target_compile_definitions(dw_dataset PRIVATE DEXWRENCH_WITH_MPI=1)
  target_link_libraries(dw_dataset PUBLIC MPI::MPI_CXX)
  set(DEXWRENCH_HAVE_MPI ON PARENT_SCOPE)
  find_program(DEXWRENCH_MPIRUN NAMES mpirun mpiexec)
  set(DEXWRENCH_MPIRUN ${DEXWRENCH_MPIRUN} PARENT_SCOPE)
endif()
message(STATUS "dexwrench: job.dataset MPI support ${MPI_CXX_FOUND}")
