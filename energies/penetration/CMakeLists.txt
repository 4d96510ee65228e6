dexwrench_add_plugin(NAME energy_penetration REGISTER register_energy_penetration
                     SOURCES penetration_energy.cc
                     CUDA_SOURCES penetration_cuda.cu)
