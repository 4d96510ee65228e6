#!/usr/bin/env bash
# Here (Debian 12): downloads the Debian packages that the GPU machine lacks for the GPU
# build (hand loading: urdfdom and what its headers include) into .device/debs (ignored;
# carried with the device tool's `carry: [".device"]`). About 0.7 MB.
#
#   bash tools/device/fetch_debs.sh dataset   # also MuJoCo, Qhull and OpenMPI for gpu_dataset.sh
#                                             # into .device/debs-dataset (about 9 MB)
set -euo pipefail
cd "$(dirname "$0")/../.."
if [ "${1:-}" = dataset ]; then
  mkdir -p .device/debs-dataset
  cd .device/debs-dataset
  apt-get download libmujoco-dev libmujoco2.2.2 libccd2 liblodepng0 libtinyxml2-9 \
    libqhull-dev libqhull-r8.0 libqhull8.0 libqhullcpp8.0 \
    libopenmpi-dev libopenmpi3 openmpi-bin openmpi-common libevent-core-2.1-7 libevent-pthreads-2.1-7 \
    libfabric1 libhwloc15 libhwloc-plugins libibverbs1 libnl-3-200 libnl-route-3-200 libpmix2 \
    libpsm-infinipath1 libpsm2-2 libucx0 librdmacm1 libmunge2 libltdl7
  ls
  exit 0
fi
mkdir -p .device/debs
cd .device/debs
apt-get download liburdfdom-dev liburdfdom-headers-dev liburdfdom-model3.0 liburdfdom-world3.0 \
  liburdfdom-sensor3.0 liburdfdom-model-state3.0 libtinyxml-dev libtinyxml2.6.2v5 \
  libconsole-bridge-dev libconsole-bridge1.0
ls
