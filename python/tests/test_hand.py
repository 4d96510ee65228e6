import os

import numpy as np
import pytest

import dexwrench as dw


def quaternion_matrix(q):
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


@pytest.fixture(scope="module")
def allegro(root):
    return dw.Hand(os.path.join(root, "hands", "allegro", "allegro.json"))


def test_forward_shapes_and_frames(allegro):
    q = allegro.seed_pose()
    assert q.shape == (allegro.q_size,) and allegro.limits.shape == (len(allegro.dof_names), 2)
    fk = allegro.forward(q)
    L, S, m = len(allegro.link_names), len(allegro.sphere_radii), len(allegro.finger_names)
    assert fk["link_frames"].shape == (L, 4, 4) and fk["spheres"].shape == (S, 3) and fk["contacts"].shape == (m, 3)
    np.testing.assert_allclose(fk["link_frames"][0], np.eye(4), atol=1e-12)  # identity root
    # Moving and turning the root moves every point rigidly.
    rng = np.random.default_rng(0)
    quat = rng.normal(size=4)
    t = np.array([0.1, -0.2, 0.3])
    moved = q.copy()
    moved[:3], moved[3:7] = t, quat
    fk2 = allegro.forward(np.stack([q, moved]), fingers=["thumb", "index"])
    assert fk2["contacts"].shape == (2, 2, 3) and fk2["fingers"] == ["thumb", "index"]
    R = quaternion_matrix(quat)
    np.testing.assert_allclose(fk2["spheres"][1], fk["spheres"] @ R.T + t, atol=1e-12)
    np.testing.assert_allclose(fk2["contacts"][1], fk["contacts"][:2] @ R.T + t, atol=1e-12)
    np.testing.assert_allclose(fk2["link_frames"][1, :, :3, :3], R @ fk["link_frames"][:, :3, :3], atol=1e-12)


def test_contacts_match_a_run(root, allegro, tmp_path):
    result = dw.run(os.path.join(root, "tasks", "box_grasp.json"),
                    overrides={"batch": 3, "optimizer.iterations": 10, "output": str(tmp_path / "run")})
    fingers = result.summary["fingers"]
    fk = allegro.forward(result.poses, fingers=fingers)
    np.testing.assert_allclose(fk["contacts"], result.hand_points, rtol=1e-9, atol=1e-12)


def test_hand_errors(root, allegro):
    with pytest.raises(dw.Error, match="unknown finger 'pinky'"):
        allegro.forward(allegro.seed_pose(), fingers=["pinky"])
    with pytest.raises(dw.Error, match=r"q: expected shape"):
        allegro.forward(np.zeros(3))
    with pytest.raises(dw.Error, match="nothing.json"):
        dw.Hand(os.path.join(root, "hands", "nothing.json"))
