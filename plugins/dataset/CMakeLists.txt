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

# Whole-process checks (dataset_check.py, Debian's python3 with numpy): kill -9 at random
# moments then resume; --shard; and mpirun -np 2 when MPI is built. Each compares the
# dataset object by object with one uninterrupted process.
if(BUILD_TESTING)
  find_program(DEXWRENCH_TEST_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(DEXWRENCH_TEST_PYTHON)
    execute_process(COMMAND ${DEXWRENCH_TEST_PYTHON} -c "import numpy" RESULT_VARIABLE dw_no_numpy
                    OUTPUT_QUIET ERROR_QUIET)
  endif()
  if(DEXWRENCH_TEST_PYTHON AND NOT dw_no_numpy)
    set(check ${CMAKE_CURRENT_SOURCE_DIR}/dataset_check.py)
    add_test(NAME dataset_kills COMMAND ${DEXWRENCH_TEST_PYTHON} ${check} kills --kills 4 --objects 6)
    add_test(NAME dataset_shards COMMAND ${DEXWRENCH_TEST_PYTHON} ${check} shards --objects 6)
    set(dw_dataset_tests dataset_kills dataset_shards)
    if(MPI_CXX_FOUND AND DEXWRENCH_MPIRUN)
      add_test(NAME dataset_mpi COMMAND ${DEXWRENCH_TEST_PYTHON} ${check} mpi --mpirun ${DEXWRENCH_MPIRUN} --ranks 2
                                        --objects 6)
      list(APPEND dw_dataset_tests dataset_mpi)
    endif()
    set_tests_properties(${dw_dataset_tests} PROPERTIES TIMEOUT 300
        ENVIRONMENT "DEXWRENCH_CLI=$<TARGET_FILE:dexwrench>;DEXWRENCH_PLUGIN_PATH=;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_btl_vader_single_copy_mechanism=none")
  else()
    message(STATUS "dexwrench: dataset process tests skipped (no /usr/bin/python3 with numpy)")
  endif()
endif()
