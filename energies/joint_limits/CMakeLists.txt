dexwrench_add_plugin(NAME energy_joint_limits REGISTER register_energy_joint_limits
                     SOURCES joint_limits_energy.cc
                     CUDA_SOURCES joint_limits_cuda.cu)
