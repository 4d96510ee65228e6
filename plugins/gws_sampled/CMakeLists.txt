dexwrench_add_plugin(NAME gws_sampled REGISTER register_gws_sampled
                     SOURCES gws_sampled.cc register.cc)
