# geometry.bvh + penetration.bvh: closest points, normals, signed distances and exact
# penetration depth on object meshes through this plugin's own BVH (no Embree, no FCL),
# on the CPU and, where CUDA is built, on the GPU.
dexwrench_add_plugin(NAME geometry_bvh REGISTER register_geometry_bvh
                     SOURCES bvh_geometry.cc bvh_build.cc register.cc
                     CUDA_SOURCES bvh_cuda.cu)
