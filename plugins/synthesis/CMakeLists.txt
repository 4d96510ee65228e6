# job.synthesis needs the CPU-only plugins (geometry, penetration) at run time only;
# it links nothing beyond the core (and Eigen, header-only, for the squeeze poses).
dexwrench_add_plugin(NAME synthesis REGISTER register_synthesis
                     SOURCES synthesis_problem.cc cuda_synthesis_problem.cc initialization.cc squeeze.cc synthesis_job.cc
                             evaluate_job.cc task_table_job.cc register.cc
                     CUDA_SOURCES cuda_synthesis_kernels.cu
                     LIBS Eigen3::Eigen)
