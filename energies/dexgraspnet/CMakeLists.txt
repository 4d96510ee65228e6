# DexGraspNet's energy terms (Wang et al. 2023, grasp_generation/utils/energy.py): force
# closure over resampled contact candidates, its distance, penetration and self-penetration.
dexwrench_add_plugin(NAME energy_dexgraspnet REGISTER register_energy_dexgraspnet
                     SOURCES dexgraspnet_energies.cc link_points.cc register.cc
                     CUDA_SOURCES dexgraspnet_cuda.cu)
