dexwrench_add_plugin(NAME energy_self_penetration REGISTER register_energy_self_penetration
                     SOURCES self_penetration_energy.cc
                     CUDA_SOURCES self_penetration_cuda.cu)
