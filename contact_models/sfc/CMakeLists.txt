dexwrench_add_plugin(NAME contact_sfc REGISTER register_contact_sfc
                     SOURCES sfc.cc register.cc
                     CUDA_SOURCES sfc_launch.cu)
