#!/usr/bin/env bash
# Here (Debian 12): downloads the Debian packages that the GPU machine lacks for the GPU
# build (hand loading: urdfdom and what its headers include) into .device/debs (ignored;
# carried with the device tool's `carry: [".device"]`). About 0.7 MB.
set -euo pipefail
cd "$(dirname "$0")/../.."
mkdir -p .device/debs
cd .device/debs
apt-get download liburdfdom-dev liburdfdom-headers-dev liburdfdom-model3.0 liburdfdom-world3.0 \
  liburdfdom-sensor3.0 liburdfdom-model-state3.0 libtinyxml-dev libtinyxml2.6.2v5 \
  libconsole-bridge-dev libconsole-bridge1.0
ls
