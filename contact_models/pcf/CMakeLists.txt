dexwrench_add_plugin(NAME contact_pcf REGISTER register_contact_pcf
                     SOURCES pcf.cc register.cc
                     CUDA_SOURCES pcf_launch.cu)
