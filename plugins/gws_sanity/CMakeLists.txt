# The GWS sanity check of Sec. V-A: exact metrics (ray length / RLE, sparsity,
# force closure) and, later, the Table I/II job. NLopt is CPU-only.
if(NOT DEXWRENCH_CPU_PLUGINS)
  return()
endif()
find_package(NLopt REQUIRED)
dexwrench_add_plugin(NAME gws_sanity REGISTER register_gws_sanity
                     SOURCES exact_metrics.cc gws_table_job.cc register.cc
                     LIBS NLopt::nlopt)
