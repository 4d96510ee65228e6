import json
import os
import subprocess

import numpy as np
import pytest

import dexwrench as dw

SMALL = {"batch": 4, "optimizer.iterations": 20, "gws.metric_samples": 2000}


def test_plugins_list_their_keys():
    found = {p["name"]: p for p in dw.plugins()}
    assert "contact.pcf" in found and "job.synthesis" in found
    pcf = found["contact.pcf"]
    assert pcf["kind"] == "contact" and pcf["library"].endswith(".so")
    assert "delta_deg" in [k["name"] for k in pcf["keys"]]
    assert all(p["kind"] == "energy" for p in dw.plugins("energy"))
    assert "energy.task_cosine" in [p["name"] for p in dw.plugins("energy")]


def test_run_matches_the_cli_and_loads_the_folder(root, cli, tmp_path):
    pipeline = os.path.join(root, "tasks", "box_grasp.json")
    out_cli, out_py = tmp_path / "cli", tmp_path / "py"
    sets = [f"{k}={json.dumps(v)}" for k, v in SMALL.items()]
    args = [cli, "run", pipeline, "--quiet"] + sum([["--set", s] for s in sets], [])
    subprocess.run(args + ["--set", f"output={out_cli}"], check=True, capture_output=True)
    result = dw.run(pipeline, overrides={**SMALL, "output": str(out_py)})
    assert isinstance(result, dw.RunResult) and result.exit_code == 0
    assert result.poses.shape[0] == 4 and result.contact_points.shape == (4, 4, 3)
    assert result.summary["settings"]["batch"] == 4
    cli_run = dw.load(str(out_cli))
    for name in ("poses", "contact_points", "epsilon", "epsilon_t", "energies"):
        np.testing.assert_array_equal(result.arrays[name], cli_run.arrays[name])
    # A dict pipeline: the same file's JSON, relative names resolved against base_dir.
    with open(pipeline) as f:
        doc = json.load(f)
    result2 = dw.run(doc, overrides={**SMALL, "output": str(tmp_path / "dict")}, base_dir=os.path.dirname(pipeline))
    np.testing.assert_array_equal(result2.poses, result.poses)


def test_dataset_folder(root, tmp_path):
    pipeline = os.path.join(root, "tasks", "box_grasp.json")
    result = dw.run(pipeline, overrides={**SMALL, "batch": 2, "object": {"type": "object.procedural", "count": 2},
                                         "object_count": 0, "output": str(tmp_path / "set")})
    assert isinstance(result, dw.Dataset) and len(result) == 2
    assert result.stacked("poses").shape[0] == 4
    again = dw.load_dataset(str(tmp_path / "set"))
    np.testing.assert_array_equal(again[1].poses, result[1].poses)


def test_pipeline_errors_carry_the_cli_message(root, cli, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"extends": os.path.join(root, "tasks", "box_grasp.json"), "batch": 0}))
    done = subprocess.run([cli, "run", str(bad)], capture_output=True, text=True)
    assert done.returncode == 1
    with pytest.raises(dw.Error) as raised:
        dw.run(str(bad))
    assert str(raised.value) == done.stderr.strip().removeprefix("error: ")
    assert "batch" in str(raised.value)
    # A key written by a file the pipeline extends is attributed to that file, as by the CLI.
    top = tmp_path / "top.json"
    top.write_text(json.dumps({"extends": "bad.json"}))
    done = subprocess.run([cli, "run", str(top)], capture_output=True, text=True)
    with pytest.raises(dw.Error) as raised:
        dw.run(str(top))
    assert str(raised.value) == done.stderr.strip().removeprefix("error: ")
    with pytest.raises(dw.Error, match=r"pipeline: .*unknown job plugin 'job.nothing'"):
        dw.run({"type": "job.nothing"})
    with pytest.raises(dw.Error, match="size"):
        dw.run(str(os.path.join(root, "tasks", "box_grasp.json")), overrides={"size": "huge"})
    with pytest.raises(FileNotFoundError):
        dw.load(str(tmp_path))
