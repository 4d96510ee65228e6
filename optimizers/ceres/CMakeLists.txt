# optimizer.ceres: Ceres' GradientProblemSolver (L-BFGS line search) per pose. CPU-only.
if(NOT DEXWRENCH_CPU_PLUGINS)
  return()
endif()
find_package(Ceres REQUIRED)
# Debian's Ceres::ceres target names the static libceres.a; the plugin links the shared
# library instead (one copy of Ceres per process, a small plugin).
find_library(DW_CERES_SHARED NAMES libceres.so ceres REQUIRED)
dexwrench_add_plugin(NAME ceres REGISTER register_ceres_optimizer
  SOURCES ceres_optimizer.cc register.cc
  LIBS ${DW_CERES_SHARED} Eigen3::Eigen)
