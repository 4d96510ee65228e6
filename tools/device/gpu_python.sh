#!/usr/bin/env bash
# Runs on the GPU machine (the device tool, `carry: [".device/debs"]` after fetch_debs.sh):
# builds the Python module with CUDA against that machine's python3 (PyTorch, pip's pybind11
# and numpy are there) and runs the Python tests, the torch/CUDA ones included. Logs go to $OUT.
#
#   bash tools/device/gpu_python.sh
set -uo pipefail
out=${OUT:-/tmp/dexwrench-out}
mkdir -p "$out"
budget=${BUDGET:-280}
left() { local l=$((budget - SECONDS - 10)); [ "$l" -lt "$1" ] && echo $((l > 5 ? l : 5)) || echo "$1"; }

# Debian packages (hand loading: urdfdom) into a prefix.
source "$(dirname "${BASH_SOURCE[0]}")/debs_prefix.sh"

py=$(command -v python3)
$py -c "import sysconfig, os; i = sysconfig.get_paths()[\"include\"]; print(\"Python.h:\", i, os.path.exists(i + \"/Python.h\"))"
{ nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv; nproc; g++ --version | head -1;
  $py -c 'import sys, torch, pybind11, numpy, pytest; print(sys.version.split()[0], "torch", torch.__version__,
  "cuda", torch.cuda.is_available(), "pybind11", pybind11.__version__, "numpy", numpy.__version__)'; } \
  > "$out/build.log" 2>&1
cat "$out/build.log"

cmake -S . -B build-gpu -DCMAKE_BUILD_TYPE=Release -DDEXWRENCH_CPU_PLUGINS=OFF -DDEXWRENCH_VIEWER_BUNDLE=OFF \
      -DCMAKE_CUDA_ARCHITECTURES=90 -DDEXWRENCH_PYTHON_EXECUTABLE="$py" \
      -Dpybind11_DIR="$($py -m pybind11 --cmakedir)" >> "$out/build.log" 2>&1 || { tail -30 "$out/build.log"; exit 1; }
grep "dexwrench:" "$out/build.log"
timeout "$(left 200)" cmake --build build-gpu -j "$(nproc)" --target dexwrench dexwrench_python >> "$out/build.log" 2>&1 ||
  { grep -E "error|Error" "$out/build.log" | head -40; exit 1; }
echo "build ok at ${SECONDS}s"

export PYTHONPATH=$PWD/build-gpu/python DEXWRENCH_CLI=$PWD/build-gpu/dexwrench DEXWRENCH_PLUGIN_PATH=
timeout "$(left 200)" $py -m pytest -p no:cacheprovider -v -rs python/tests/test_torch.py python/tests/test_energy.py \
  python/tests/test_gws.py ${PYTEST_ARGS:-} > "$out/pytest.log" 2>&1
echo "pytest exit $? at ${SECONDS}s"
grep -E "PASSED|FAILED|SKIPPED|ERROR|passed|failed" "$out/pytest.log" | head -40
# The GPU gws against the CPU one, and its time (K = 1e6, m = 5).
timeout "$(left 60)" $py - <<'PY' 2>&1 | tee "$out/gws_cuda.txt"
import time, numpy as np, dexwrench as dw
rng = np.random.default_rng(0); x = rng.normal(size=(5, 3)); x /= np.linalg.norm(x, axis=1, keepdims=True)
p, n = 0.05 * x, -x
c = dw.gws(p, n, 0.5, 1_000_000, 15); g = dw.gws(p, n, 0.5, 1_000_000, 15, backend="cuda")
print("cuda:", dw.cuda_device(), "max |cpu - cuda| / max |w|:", float(np.abs(c.points - g.points).max() / np.abs(c.points).max()))
for backend in ("cpu", "cuda"):
    ts = []
    for _ in range(10):
        t = time.perf_counter(); dw.gws(p, n, 0.5, 1_000_000, 15, backend=backend); ts.append(time.perf_counter() - t)
    print(backend, "gws K=1e6 m=5 from Python, median ms:", 1e3 * sorted(ts)[5])
PY
