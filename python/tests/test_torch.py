"""The PyTorch wrapper: CPU tensors everywhere torch is installed, CUDA tensors where the
build has CUDA and a GPU is present."""
import numpy as np
import pytest

torch = pytest.importorskip("torch")

import dexwrench as dw  # noqa: E402
from dexwrench.autograd import task_energy  # noqa: E402
from conftest import sphere_contacts  # noqa: E402


def make_energy():
    return dw.TaskEnergy(w=[0, 0, 1, 0, 0, 0.5], gamma_deg=20, mu=0.5, samples=128, delta=15, seed=1)


def test_cpu_tensors_match_numpy():
    energy = make_energy()
    p, n = sphere_contacts(3, seed=2, batch=4)
    pt = torch.tensor(p, requires_grad=True)
    nt = torch.tensor(n, requires_grad=True)
    weights = torch.arange(1.0, 5.0, dtype=torch.float64)
    loss = (task_energy(pt, nt, energy) * weights).sum()
    loss.backward()
    e, gp, gn = energy.evaluate(p, n)
    assert loss.item() == pytest.approx(float((e * weights.numpy()).sum()), rel=1e-12)
    np.testing.assert_allclose(pt.grad.numpy(), gp * weights.numpy()[:, None, None], rtol=1e-12)
    np.testing.assert_allclose(nt.grad.numpy(), gn * weights.numpy()[:, None, None], rtol=1e-12)
    # a single case (m, 3) gives a scalar
    one = task_energy(pt[0].detach().requires_grad_(), nt[0].detach(), energy)
    assert one.dim() == 0


def cuda_inputs(m, seed, batch):
    p, n = sphere_contacts(m, seed=seed, batch=batch)
    pt = torch.tensor(p, dtype=torch.float32, device="cuda", requires_grad=True)
    nt = torch.tensor(n, dtype=torch.float32, device="cuda", requires_grad=True)
    return p, n, pt, nt


cuda = pytest.mark.skipif(not (torch.cuda.is_available() and dw.cuda_available()),
                          reason="needs a GPU and a CUDA build")


@cuda
def test_cuda_tensors_match_the_cpu_and_finite_differences():
    energy = make_energy()
    p, n, pt, nt = cuda_inputs(3, seed=5, batch=64)
    e = task_energy(pt, nt, energy)
    assert e.is_cuda and e.shape == (64,)
    e.sum().backward()
    e_cpu, gp_cpu, gn_cpu = energy.evaluate(p, n)
    scale = np.abs(e_cpu).max()
    np.testing.assert_allclose(e.detach().cpu().numpy(), e_cpu, rtol=1e-3, atol=1e-4 * scale)
    np.testing.assert_allclose(pt.grad.cpu().numpy(), gp_cpu, rtol=2e-2, atol=2e-3 * np.abs(gp_cpu).max())
    np.testing.assert_allclose(nt.grad.cpu().numpy(), gn_cpu, rtol=2e-2, atol=2e-3 * np.abs(gn_cpu).max())
    # The GPU's gradient against finite differences of the energy in double precision, along a
    # random direction. (Differencing the float32 GPU energy needs a step of ~1 mm to beat its
    # rounding, across which the support mapping's argmax switches: the energy is only piecewise
    # smooth, and 11 of 64 poses disagreed for that reason on an H100.)
    rng = np.random.default_rng(1)
    d = rng.normal(size=p.shape)
    h = 1e-6
    fd = (energy.evaluate(p + h * d, n)[0] - energy.evaluate(p - h * d, n)[0]) / (2 * h)
    analytic = (pt.grad.cpu().numpy().astype(np.float64) * d).sum(axis=(1, 2))
    np.testing.assert_allclose(analytic, fd, rtol=5e-2, atol=5e-2 * float(np.abs(fd).max()))


@cuda
def test_cuda_path_copies_nothing_to_the_host():
    energy = make_energy()
    _, _, pt, nt = cuda_inputs(4, seed=6, batch=256)
    task_energy(pt, nt, energy).sum().backward()  # prepared (uploads u and the targets once)
    torch.cuda.synchronize()
    from torch.profiler import ProfilerActivity, profile
    with profile(activities=[ProfilerActivity.CPU, ProfilerActivity.CUDA]) as prof:
        for _ in range(3):
            e = task_energy(pt, nt, energy)
            e.sum().backward()
        torch.cuda.synchronize()
    names = [ev.name for ev in prof.events()]
    copies = [x for x in names if "memcpy" in x.lower() and ("dtoh" in x.lower() or "htod" in x.lower()
                                                             or "devicetohost" in x.lower() or "hosttodevice" in x.lower())]
    kernels = [x for x in names if "cost_kernel" in x or "normalize_kernel" in x]
    assert kernels, "the profiler saw none of dexwrench's kernels: it cannot tell about copies either"
    assert not copies, copies
