import json
import subprocess

import numpy as np
import pytest

import dexwrench as dw
from conftest import sphere_contacts
from ticker import tick_rates


def test_matches_the_cli(cli, tmp_path):
    p, n = sphere_contacts(5, seed=1)
    contacts = tmp_path / "contacts.json"
    contacts.write_text(json.dumps({"points": p.tolist(), "normals": n.tolist()}))
    out = tmp_path / "gws.json"
    subprocess.run([cli, "gws", "--contacts", str(contacts), "--mu", "0.4", "--samples", "3000", "--delta", "10",
                    "--seed", "3", "--npy", "--out", str(out)], check=True, capture_output=True)
    doc = json.loads(out.read_text())
    g = dw.gws(p, n, mu=0.4, samples=3000, delta=10, seed=3)
    assert g.points.shape == (3000, 6) and g.points.dtype == np.float32
    np.testing.assert_array_equal(g.points, np.load(str(out) + ".points.npy"))
    np.testing.assert_array_equal(g.directions, np.load(str(out) + ".directions.npy"))
    assert g.epsilon == pytest.approx(doc["epsilon"], rel=1e-9)
    np.testing.assert_allclose(g.center, doc["center"], rtol=1e-9, atol=1e-15)
    assert g.scale == pytest.approx(doc["scale"], rel=1e-9)
    # The soft contact model and no normalization reach the same code.
    subprocess.run([cli, "gws", "--contacts", str(contacts), "--mu", "0.4", "--model", "sfc", "--mu2", "0.2",
                    "--samples", "500", "--delta", "0", "--no-normalize", "--npy", "--out", str(out)],
                   check=True, capture_output=True)
    g = dw.gws(p, n, mu=0.4, samples=500, delta=0, model="sfc", mu2=0.2, normalize=False)
    np.testing.assert_array_equal(g.points, np.load(str(out) + ".points.npy"))
    assert g.scale == 1.0 and not g.center.any()


@pytest.mark.skipif(not dw.cuda_available(), reason="needs a CUDA build and a GPU")
def test_cuda_backend_matches_the_cpu():
    p, n = sphere_contacts(5, seed=8, batch=2)
    c = dw.gws(p, n, mu=0.5, samples=100000, delta=15)
    g = dw.gws(p, n, mu=0.5, samples=100000, delta=15, backend="cuda")
    assert np.abs(g.points - c.points).max() <= 1e-5 * np.abs(c.points).max()
    np.testing.assert_allclose(g.epsilon, c.epsilon, rtol=1e-5)


def test_support_epsilon_matches_the_cli_and_lies_below_the_papers(cli, tmp_path):
    p, n = sphere_contacts(5, seed=4, batch=2)
    g = dw.gws(p, n, mu=0.5, samples=20000, delta=0, support=True)
    assert g.epsilon_support.shape == (2,)
    assert dw.gws(p[0], n[0], mu=0.5, samples=20000, delta=0).epsilon_support is None
    for b in range(2):
        contacts = tmp_path / "contacts.json"
        contacts.write_text(json.dumps({"points": p[b].tolist(), "normals": n[b].tolist()}))
        out = tmp_path / "gws.json"
        subprocess.run([cli, "gws", "--contacts", str(contacts), "--mu", "0.5", "--samples", "20000", "--delta", "0",
                        "--out", str(out)], check=True, capture_output=True)
        assert g.epsilon_support[b] == pytest.approx(json.loads(out.read_text())["epsilon_support"], rel=1e-9)
        # an upper bound of epsilon below the sampled support values, hence below the paper's estimate
        h = np.einsum("kj,kj->k", g.directions.astype(np.float64), g.points[b].astype(np.float64))
        assert 0 <= g.epsilon_support[b] <= h.min() * (1 + 1e-9) and g.epsilon_support[b] < g.epsilon[b]


def test_batch_equals_cases_and_arrays_are_views():
    p, n = sphere_contacts(4, seed=2, batch=3)
    g = dw.gws(p, n, mu=0.5, samples=2000, delta=15)
    assert g.points.shape == (3, 2000, 6) and g.epsilon.shape == (3,) and g.center.shape == (3, 3)
    for b in range(3):
        one = dw.gws(p[b], n[b], mu=0.5, samples=2000, delta=15)
        np.testing.assert_array_equal(g.points[b], one.points)
        assert g.epsilon[b] == one.epsilon
        # epsilon is the smallest |w_k|
        assert one.epsilon == pytest.approx(np.linalg.norm(one.points.astype(np.float64), axis=1).min(), rel=1e-6)
        assert dw.epsilon(one.points) == pytest.approx(one.epsilon, rel=1e-12)
        # the same directions, not a copy of them
        assert np.shares_memory(one.directions, g.directions)
    # No copy out: the result views the C++ buffer, column-major [6][K].
    assert not g.points.flags.owndata and g.points[0].T.flags.c_contiguous
    assert not g.directions.flags.writeable


def test_epsilon_t():
    # Four contacts around a sphere: force closure, so every TWS direction has room.
    p = np.array([[0.05, 0, 0], [-0.05, 0, 0], [0, 0.05, 0], [0, -0.05, 0.0]])
    n = -p / 0.05
    g = dw.gws(p, n, mu=0.5, samples=20000, delta=0)
    et = dw.epsilon_t(g.points, g.directions, [0, 0, 1, 0, 0, 0], gamma_deg=10)
    assert et > 0
    # the ball of radius epsilon fits inside, so the boundary along any t lies beyond it
    # (up to the sampling of the directions)
    assert et >= 0.9 * g.epsilon
    # One contact pushing along +x cannot resist a push along +x: epsilon_t is 0 there.
    one = dw.gws(np.zeros((1, 3)), np.array([[1.0, 0, 0]]), mu=0.5, samples=5000, delta=0)
    assert dw.epsilon_t(one.points, one.directions, [-1, 0, 0, 0, 0, 0], gamma_deg=5) == 0
    with pytest.raises(dw.Error, match="gamma_deg"):
        dw.epsilon_t(g.points, g.directions, [0, 0, 1, 0, 0, 0], gamma_deg=200)


@pytest.mark.skipif(not hasattr(dw, "exact_ray_length"), reason="built without the NLopt plugins")
def test_exact_ray_length():
    p, n = np.zeros((1, 3)), np.array([[1.0, 0, 0]])
    assert dw.exact_ray_length(p, n, [1, 0, 0, 0, 0, 0], mu=0.5) == pytest.approx(1.0, abs=1e-9)
    s = np.sqrt(1 + 0.25)
    assert dw.exact_ray_length(p, n, [1 / s, 0.5 / s, 0, 0, 0, 0], mu=0.5) == pytest.approx(s, abs=1e-9)
    assert dw.exact_ray_length(p, n, [-1, 0, 0, 0, 0, 0], mu=0.5) == pytest.approx(0.0, abs=1e-9)
    with pytest.raises(dw.Error, match="unit direction"):
        dw.exact_ray_length(p, n, [2, 0, 0, 0, 0, 0], mu=0.5)


def test_errors_carry_the_messages(cli, tmp_path):
    p, n = sphere_contacts(3, seed=4)
    bad = n.copy()
    bad[1] *= 2
    with pytest.raises(dw.Error, match=r"contact 1: expected a unit normal, got length 2"):
        dw.gws(p, bad, mu=0.5, samples=100, delta=15)
    with pytest.raises(ValueError, match=r"points: expected 3 coordinates per contact"):
        dw.gws(p[:, :2], n[:, :2], mu=0.5, samples=100, delta=15)
    with pytest.raises(dw.Error, match=r"backend: expected \"cpu\" or \"cuda\""):
        dw.gws(p, n, mu=0.5, samples=100, delta=15, backend="gpu")
    if not dw.cuda_available():
        with pytest.raises(dw.Error, match=r"gws: backend cuda: "):
            dw.gws(p, n, mu=0.5, samples=100, delta=15, backend="cuda")
    with pytest.raises(dw.Error, match=r"model=cone.*unknown"):
        dw.gws(p, n, mu=0.5, samples=100, delta=15, model="cone")
    # The contact model's own message, as the CLI prints it.
    contacts = tmp_path / "c.json"
    contacts.write_text(json.dumps({"points": p.tolist(), "normals": n.tolist()}))
    done = subprocess.run([cli, "gws", "--contacts", str(contacts), "--mu", "0.5", "--samples", "100",
                           "--delta", "60", "--out", str(tmp_path / "o.json")], capture_output=True, text=True)
    assert done.returncode == 1
    cli_message = done.stderr.strip().removeprefix("error: ")
    with pytest.raises(dw.Error) as raised:
        dw.gws(p, n, mu=0.5, samples=100, delta=60)
    # the same message after the argument name ("--model pcf" there, "model=pcf" here)
    assert str(raised.value).split(": ", 1)[1] == cli_message.split(": ", 1)[1]


def test_a_second_thread_runs_during_a_long_call():
    p, n = sphere_contacts(5, seed=5)
    dw.gws(p, n, mu=0.5, samples=1000, delta=15)  # plugins warm
    idle, during, seconds = tick_rates(lambda: dw.gws(p, n, mu=0.5, samples=3_000_000, delta=15, seed=11), 0.3)
    # With the GIL held the other thread could not tick at all during the call; on a busy
    # machine it still gets a fair share of its idle rate.
    assert seconds > 0.05
    assert during >= 0.2 * idle, (during, idle, seconds)


def test_support_epsilon_t_matches_the_cli_and_lies_below_the_samples(cli, tmp_path):
    p, n = sphere_contacts(5, seed=5, batch=2)
    w = [0, 0, 1, 0, 0.3, 0]
    g = dw.gws(p, n, mu=0.5, samples=20000, delta=0, support=True, tws=w, gamma_deg=30)
    assert g.epsilon_t_support.shape == (2,)
    assert dw.gws(p[0], n[0], mu=0.5, samples=2000, delta=0, support=True).epsilon_t_support is None
    for b in range(2):
        contacts = tmp_path / "contacts.json"
        contacts.write_text(json.dumps({"points": p[b].tolist(), "normals": n[b].tolist()}))
        out = tmp_path / "gws.json"
        subprocess.run([cli, "gws", "--contacts", str(contacts), "--mu", "0.5", "--samples", "20000", "--delta", "0",
                        "--tws", ",".join(map(str, w)), "--gamma", "30", "--out", str(out)], check=True,
                       capture_output=True)
        written = json.loads(out.read_text())
        assert g.epsilon_t_support[b] == pytest.approx(written["epsilon_t_support"], rel=1e-9)
        sampled = dw.epsilon_t(g.points[b], g.directions, w, gamma_deg=30)
        assert sampled == pytest.approx(written["epsilon_t"], rel=1e-9)
        # between Eq. 3's epsilon (the cap's rays are some of all rays) and the samples' value
        assert g.epsilon_support[b] * (1 - 1e-2) <= g.epsilon_t_support[b] <= sampled * (1 + 1e-9)
    with pytest.raises(dw.Error, match="tws/gamma_deg"):
        dw.gws(p[0], n[0], mu=0.5, samples=100, delta=0, support=True, tws=[0] * 6)
    with pytest.raises(dw.Error, match="needs support=True"):
        dw.gws(p[0], n[0], mu=0.5, samples=100, delta=0, tws=w)
