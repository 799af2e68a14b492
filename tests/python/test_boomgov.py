"""The Python module (tools/python, docs/python.md): the governed paper scenario equals `boomgov
run`'s to 1e-12, errors carry the command line's one-line message, the governor steps with numpy
arrays. Run by ctest (Python.pytest) with PYTHONPATH at the built module and BOOMGOV_CLI,
BOOMGOV_SOURCE_DIR set."""
import csv
import math
import os
import subprocess
import tempfile

import numpy as np
import pytest

import boomgov

SOURCE = os.environ["BOOMGOV_SOURCE_DIR"]
CLI = os.environ["BOOMGOV_CLI"]
SITE = os.path.join(SOURCE, "sites", "mason_wall.yaml")
DEG = math.pi / 180


@pytest.fixture(scope="module")
def paper():
    return boomgov.compile_site(SITE)


def cli_error(*args):
    """The message `boomgov ...` prints after 'boomgov: error: ', and its exit code."""
    p = subprocess.run([CLI, *args], capture_output=True, text=True)
    lines = [l for l in p.stderr.splitlines() if l.startswith("boomgov: error: ")]
    assert len(lines) == 1, p.stderr
    return lines[0][len("boomgov: error: "):], p.returncode


def test_governed_paper_scenario_equals_boomgov_run(paper, tmp_path):
    p = subprocess.run([CLI, "run", SITE, "-o", str(tmp_path)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    with open(tmp_path / "trajectory.csv") as f:
        rows = list(csv.DictReader(f))
    run = boomgov.simulate(paper, "paper", governor="erg")
    assert len(rows) == len(run["t"]) > 10000
    names = ["theta1", "theta2", "theta3", "theta4", "dtheta1", "dtheta2", "dtheta3", "dtheta4"]
    cli_x = np.array([[float(r[n]) for n in names] for r in rows])
    cli_v = np.array([[float(r["applied_theta3"]), float(r["applied_theta4"])] for r in rows])
    cli_u = np.array([[float(r["u3"]), float(r["u4"])] for r in rows])
    assert np.max(np.abs(cli_x - run["x"])) <= 1e-12
    assert np.max(np.abs(cli_v - run["applied"])) <= 1e-12
    assert np.max(np.abs(cli_u - run["u"])) <= 1e-12
    assert np.max(np.abs(np.array([float(r["t"]) for r in rows]) - run["t"])) <= 1e-12
    assert [r["governor_status"] for r in rows] == run["status"]
    assert run["violations"] == []
    assert all(ref["reached"] for ref in run["references"])
    assert run["peak_swing"] < 5 * DEG


def test_ungoverned_run_breaks_the_swing_limit(paper):
    run = boomgov.simulate(paper, "paper", governor="none")
    assert any(v["kind"].startswith("swing") for v in run["violations"])


def test_governor_steps_with_numpy_arrays(paper):
    g = boomgov.Governor(paper)
    x = np.array([0, 0, 105 * DEG, 90 * DEG, 0, 0, 0, 0])
    v, status, margin, limiting = g.reset(x, x[2:4])
    assert status == "ok" and margin > 0 and v.shape == (2,)
    r = np.array([59 * DEG, -48 * DEG])
    for _ in range(100):
        v, status, margin, limiting = g.step(x, r)
        assert status in ("ok", "holding")
    assert np.linalg.norm(v - r) < np.linalg.norm(x[2:4] - r)
    assert isinstance(g.describe(limiting), str)
    u = g.torque(x, v)
    assert u.shape == (2,) and np.all(np.isfinite(u))
    _, status, _, _ = g.step(np.array([0, 0, math.nan, 0, 0, 0, 0, 0]), r)
    assert status == "invalid_input"
    with pytest.raises(TypeError):
        g.step(np.zeros(7), r)  # wrong shape: refused by the binding, not read past its end


def test_artifact_round_trip_and_properties(paper, tmp_path):
    path = str(tmp_path / "paper.artifact.json")
    paper.save(path)
    loaded = boomgov.load_artifact(path)
    assert loaded.site_name == "mason_wall"
    assert loaded.scenarios == paper.scenarios == ["paper"]
    assert loaded.limits["swing"] == pytest.approx(5 * DEG)
    assert loaded.polygons == paper.polygons > 0
    assert loaded.governor_period == 0.01


def test_errors_carry_the_command_lines_message(tmp_path):
    missing = str(tmp_path / "missing.artifact.json")
    with pytest.raises(boomgov.Error) as e:
        boomgov.load_artifact(missing)
    assert isinstance(e.value, ValueError)
    message, code = cli_error("run", missing, "-o", str(tmp_path / "out"))
    assert str(e.value) == message and code == 2

    bad = tmp_path / "bad.yaml"
    with open(SITE) as f:
        text = f.read()
    bad.write_text(text.replace("boom_length: 2", "boom_length: -2"))
    with pytest.raises(boomgov.Error) as e:
        boomgov.compile_site(str(bad))
    message, code = cli_error("compile", str(bad), "-o", str(tmp_path / "bad.json"))
    assert str(e.value) == message and code == 2
    assert "boom_length" in message

    corrupt = tmp_path / "corrupt.artifact.json"
    corrupt.write_text('{"format": "boomgov-artifact", "schema_version": 1')
    with pytest.raises(boomgov.Error):
        boomgov.load_artifact(str(corrupt))
    with pytest.raises(boomgov.Error):
        boomgov.simulate(boomgov.compile_site(SITE), "no such scenario")


def test_the_documented_example_runs(tmp_path):
    out = tmp_path / "governed_run.png"
    example = os.path.join(SOURCE, "tools", "python", "examples", "plot_governed_run.py")
    p = subprocess.run([os.sys.executable, example, SITE, str(out)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert out.stat().st_size > 10000
    assert "references reached after" in p.stdout


def test_a_trusted_key_refuses_an_unsigned_artifact(paper, tmp_path):
    key = str(tmp_path / "key")
    assert subprocess.run([CLI, "keygen", "-o", key], capture_output=True).returncode == 0
    signed = str(tmp_path / "signed.json")
    p = subprocess.run([CLI, "compile", SITE, "-o", signed, "--sign", key + ".key"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert boomgov.load_artifact(signed, trusted_key=key + ".pub").site_name == "mason_wall"
    unsigned = str(tmp_path / "unsigned.json")
    paper.save(unsigned)
    with pytest.raises(boomgov.Error) as e:
        boomgov.load_artifact(unsigned, trusted_key=key + ".pub")
    assert "signature" in str(e.value)
