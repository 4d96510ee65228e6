# energy.bodex_qp: BODex's QP grasp energy (CPU and CUDA). No dependency.
dexwrench_add_plugin(NAME energy_bodex_qp REGISTER register_energy_bodex_qp
                     SOURCES bodex_qp.cc register.cc
                     CUDA_SOURCES bodex_qp_cuda.cu)

# Benchmark: one batched evaluation on the CPU and on the GPU (tools/device/gpu_bodex.sh).
add_executable(dexwrench_bench_bodex_qp bench_bodex_qp.cc)
target_link_libraries(dexwrench_bench_bodex_qp PRIVATE dw_energy_bodex_qp dw_contact_pcf)
set_target_properties(dexwrench_bench_bodex_qp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
