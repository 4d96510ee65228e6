import numpy as np
import pytest

import dexwrench as dw
from conftest import sphere_contacts


def finite_difference(f, x, h=1e-6):
    g = np.zeros_like(x)
    for i in np.ndindex(x.shape):
        xp, xm = x.copy(), x.copy()
        xp[i] += h
        xm[i] -= h
        g[i] = (f(xp) - f(xm)) / (2 * h)
    return g


@pytest.mark.parametrize("distance", ["cosine", "l2"])
@pytest.mark.parametrize("model", ["pcf", "sfc"])
def test_gradient_matches_finite_differences(distance, model):
    energy = dw.TaskEnergy(w=[0, 0, 1, 0, 0, 0.5], gamma_deg=20, mu=0.5, samples=64, delta=15,
                           model=model, mu2=0.1, distance=distance, seed=2)
    p, n = sphere_contacts(3, seed=7)
    e, gp, gn = energy.evaluate(p, n)
    assert isinstance(e, float) and gp.shape == (3, 3) and gn.shape == (3, 3)
    fd_p = finite_difference(lambda x: energy.evaluate(x, n, False)[0], p)
    np.testing.assert_allclose(gp, fd_p, rtol=1e-4, atol=1e-5 * max(1, abs(e)))
    # dE/dn along directions that keep |n| = 1 to first order (tangent to the sphere).
    rng = np.random.default_rng(0)
    for _ in range(3):
        d = rng.normal(size=n.shape)
        d -= (d * n).sum(-1, keepdims=True) * n
        h = 1e-6

        def at(s):
            nn = n + s * d
            return energy.evaluate(p, nn / np.linalg.norm(nn, axis=-1, keepdims=True), False)[0]

        fd = (at(h) - at(-h)) / (2 * h)
        assert (gn * d).sum() == pytest.approx(fd, rel=1e-4, abs=1e-5 * max(1, abs(e)))


def test_batch_equals_cases_and_cosine_range():
    energy = dw.TaskEnergy(w=[1, 0, 0, 0, 0, 0], gamma_deg=180, mu=0.5, samples=100)
    p, n = sphere_contacts(4, seed=3, batch=5)
    e, gp, gn = energy.evaluate(p, n)
    assert e.shape == (5,) and gp.shape == (5, 4, 3)
    for b in range(5):
        eb, gpb, gnb = energy.evaluate(p[b], n[b])
        assert eb == pytest.approx(e[b], rel=1e-12)
        np.testing.assert_allclose(gpb, gp[b], rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(gnb, gn[b], rtol=1e-12, atol=1e-14)
    assert np.all(np.abs(e) <= energy.samples)
    # A different number of contacts re-prepares the energy.
    e3, _, _ = energy.evaluate(p[:, :3], n[:, :3])
    assert e3.shape == (5,) and not np.allclose(e3, e)
    assert energy.directions.shape == (100, 6)
    np.testing.assert_array_equal(energy.directions, dw.directions(100, 0))


def test_energy_errors():
    with pytest.raises(dw.Error, match="distance"):
        dw.TaskEnergy(w=[1, 0, 0, 0, 0, 0], gamma_deg=10, mu=0.5, distance="l1")
    with pytest.raises(dw.Error, match="w/gamma_deg"):
        dw.TaskEnergy(w=[0, 0, 0, 0, 0, 0], gamma_deg=10, mu=0.5)
    energy = dw.TaskEnergy(w=[1, 0, 0, 0, 0, 0], gamma_deg=10, mu=0.5)
    p, n = sphere_contacts(2, seed=1, batch=2)
    n[1, 0] = [0, 0, 0.5]
    with pytest.raises(dw.Error, match=r"case 1: contact 0: expected a unit normal"):
        energy.evaluate(p, n)
    # numpy arrays are not device arrays (or there is no GPU at all)
    with pytest.raises(dw.Error, match="expected a CUDA array" if dw.cuda_available() else "evaluate_device"):
        energy.evaluate_device(p, n, np.zeros(2))
