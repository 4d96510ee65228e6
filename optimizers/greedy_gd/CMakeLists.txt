# optimizer.greedy_gd: the paper's gradient descent with greedy line search. No dependency.
dexwrench_add_plugin(NAME greedy_gd REGISTER register_greedy_gd
  SOURCES greedy_gd.cc register.cc
  CUDA_SOURCES greedy_gd_cuda.cu)
