# optimizer.nlopt: NLopt's local optimizers (L-BFGS, MMA, SLSQP, BOBYQA, Nelder-Mead,
# COBYLA) per pose, in a tangent chart that is re-centred when needed. CPU-only.
if(NOT DEXWRENCH_CPU_PLUGINS)
  return()
endif()
find_package(NLopt REQUIRED)
dexwrench_add_plugin(NAME nlopt REGISTER register_nlopt_optimizer
  SOURCES nlopt_optimizer.cc register.cc
  LIBS NLopt::nlopt)
