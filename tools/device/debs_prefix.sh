# Sourced by the GPU machine's scripts (tools/device/gpu_*.sh): unpacks the Debian packages of
# .device/debs (fetch_debs.sh) into a prefix and points CMake and the loader at it; their
# CMake files name /usr, so they are rewritten to the prefix.
prefix=/tmp/dw-prefix
mkdir -p $prefix
for f in .device/debs/*.deb; do dpkg -x "$f" $prefix; done
grep -rl '/usr/' $prefix/usr/lib/x86_64-linux-gnu/*/cmake $prefix/usr/share/*/cmake 2>/dev/null |
  xargs -r sed -i "s#\"/usr/#\"$prefix/usr/#g; s#;/usr/#;$prefix/usr/#g"
export CMAKE_PREFIX_PATH=$prefix/usr
export LD_LIBRARY_PATH=$prefix/usr/lib/x86_64-linux-gnu:${LD_LIBRARY_PATH:-}
export LIBRARY_PATH=$prefix/usr/lib/x86_64-linux-gnu:${LIBRARY_PATH:-}  # the linker too (-ltinyxml from urdfdom's CMake files)
