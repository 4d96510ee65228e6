dexwrench_add_plugin(NAME energy_distance REGISTER register_energy_distance
                     SOURCES distance_energy.cc
                     CUDA_SOURCES distance_cuda.cu)
