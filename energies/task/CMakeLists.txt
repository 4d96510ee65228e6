dexwrench_add_plugin(NAME energy_task REGISTER register_energy_task
                     SOURCES task_energy.cc register.cc
                     CUDA_SOURCES task_energy_cuda.cu)
