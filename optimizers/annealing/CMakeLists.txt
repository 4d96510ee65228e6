# optimizer.annealing: DexGraspNet's optimizer (grasp_generation/utils/optimizer.py). No dependency.
dexwrench_add_plugin(NAME annealing REGISTER register_annealing
  SOURCES annealing.cc register.cc
  CUDA_SOURCES annealing_cuda.cu)
