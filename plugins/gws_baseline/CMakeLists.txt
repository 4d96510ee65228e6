# gws.discretized: the Qhull discretization baseline of Table I (a CPU-only plugin).
if(NOT DEXWRENCH_CPU_PLUGINS)
  return()
endif()
find_package(Qhull REQUIRED)
dexwrench_add_plugin(NAME gws_baseline REGISTER register_gws_baseline
                     SOURCES discretized.cc register.cc
                     LIBS Qhull::qhull_r)
