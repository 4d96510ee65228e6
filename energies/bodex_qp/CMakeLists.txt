# energy.bodex_qp: BODex's QP grasp energy (CPU and CUDA). No dependency.
dexwrench_add_plugin(NAME energy_bodex_qp REGISTER register_energy_bodex_qp
                     SOURCES bodex_qp.cc register.cc
                     CUDA_SOURCES bodex_qp_cuda.cu)
