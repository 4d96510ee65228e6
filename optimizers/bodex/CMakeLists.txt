# optimizer.bodex: BODex's momentum descent with per-group normalized gradients. No dependency.
dexwrench_add_plugin(NAME optimizer_bodex REGISTER register_optimizer_bodex
  SOURCES bodex_optimizer.cc register.cc
  CUDA_SOURCES bodex_optimizer_cuda.cu)
