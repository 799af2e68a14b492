"""The Python module (tools/python, docs/python.md): the governed paper scenario equals `boomgov
run`'s to 1e-12, errors carry the command line's one-line message, the governor steps with numpy
arrays, boomgov.verify reports what `boomgov verify` reports and ends with its exit status. Run by ctest (Python.pytest) with PYTHONPATH at the built module and BOOMGOV_CLI,
BOOMGOV_SOURCE_DIR set."""
import csv
import json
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


def edited_site(path, old, new):
    """The paper's site with the text `old` (which must be there) replaced by `new`, written to path."""
    with open(SITE) as f:
        text = f.read()
    assert old in text
    path.write_text(text.replace(old, new))
    return path


def cli_error(*args):
    """The message `boomgov ...` prints after 'boomgov: error: ', and its exit code."""
    p = subprocess.run([CLI, *args], capture_output=True, text=True)
    lines = [l for l in p.stderr.splitlines() if l.startswith("boomgov: error: ")]
    assert len(lines) == 1, p.stderr
    return lines[0][len("boomgov: error: "):], p.returncode


@pytest.fixture(scope="module")
def paper_run(tmp_path_factory):
    """`boomgov run` of the paper scenario: its output directory."""
    out = tmp_path_factory.mktemp("paper_run")
    p = subprocess.run([CLI, "run", SITE, "-o", str(out)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return out


def test_governed_paper_scenario_equals_boomgov_run(paper, paper_run):
    with open(paper_run / "trajectory.csv") as f:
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


def test_governor_carries_the_integrator_with_integral_action(tmp_path):
    """As the C interface: reset zeroes xi, each torque() advances it one control period, step() reads it."""
    anchor = "    input: [1, 1]\n"
    site = edited_site(tmp_path / "integral.yaml", anchor, anchor + "  integral: {enabled: true}\n")
    g = boomgov.Governor(boomgov.compile_site(str(site)))
    x = np.array([0, 0, 105 * DEG, 90 * DEG, 0, 0, 0, 0])
    v = np.array([104 * DEG, 90 * DEG])
    _, status, _, _ = g.reset(x, x[2:4])
    assert status == "ok" and np.all(g.integrator() == 0)
    u0 = g.torque(x, v)
    assert np.allclose(g.integrator(), g.control_period * (x[2:4] - v), rtol=0, atol=1e-15)
    u1 = g.torque(x, v)  # the same sample: only -K_i xi differs
    assert abs(u1[0] - u0[0]) > 0 and np.allclose(g.integrator(), 2 * g.control_period * (x[2:4] - v), rtol=0, atol=1e-15)
    r = np.array([59 * DEG, -48 * DEG])
    for _ in range(50):
        _, status, margin, _ = g.step(x, r)
        assert status in ("ok", "holding") and math.isfinite(margin)
    g.reset(x, x[2:4])
    assert np.all(g.integrator() == 0)


def test_governor_weighs_the_payload_at_rest(paper):
    """Still for a second at v, the commanded pitch torque holds the told 3.5 kg (docs/erg.md, W1)."""
    g = boomgov.Governor(paper)
    x = np.array([0, 0, 60 * DEG, 30 * DEG, 0, 0, 0, 0])
    g.reset(x, x[2:4])
    assert math.isnan(g.payload_at_rest)
    for _ in range(150):
        g.step(x, x[2:4])
    assert abs(g.payload_at_rest - 3.5) < 1e-9
    g.reset(x, x[2:4])
    assert math.isnan(g.payload_at_rest)


def test_set_payload_refuses_what_the_artifact_does_not_cover(paper):
    g = boomgov.Governor(paper)
    g.set_payload(3.5)  # the paper's site declares no payload range: its nominal payload, exactly
    with pytest.raises(boomgov.Error, match="payload 4 kg lies outside the range 3.5 .. 3.5 kg"):
        g.set_payload(4.0)
    with pytest.raises(boomgov.Error, match="payload accuracy 5 % is worse than the 0 %"):
        g.set_payload(3.5, 0.05)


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


def cli_verify(*args):
    """`boomgov verify ... -o REPORT`: (exit code, the line it prints, the report it writes)."""
    with tempfile.TemporaryDirectory() as d:
        report = os.path.join(d, "verify.json")
        p = subprocess.run([CLI, "verify", *args, "-o", report], capture_output=True, text=True)
        assert p.stderr == "", p.stderr
        with open(report) as f:
            return p.returncode, p.stdout.strip(), json.load(f)


def same_as_the_command(result, code, line, report):
    """boomgov.verify's dict is the command's report, plus its line and exit status."""
    assert result["exit_code"] == code
    assert result["summary"] == line
    assert {k: v for k, v in result.items() if k not in ("status", "exit_code", "summary")}.keys() == report.keys()
    for key, value in report.items():
        if key == "obstacles":
            assert len(result[key]) == len(value)
            for ours, theirs in zip(result[key], value):
                assert ours.keys() == theirs.keys()
                for k, v in theirs.items():
                    if k.endswith("_at"):
                        assert isinstance(ours[k], np.ndarray) and ours[k].shape == (3,)
                        assert np.array_equal(ours[k], np.array(v))
                    else:
                        assert ours[k] == v, k
        elif key == "first_intrusion" and value is not None:
            assert isinstance(result[key]["point"], np.ndarray)
            assert np.array_equal(result[key]["point"], np.array(value["point"]))
            assert {k: v for k, v in result[key].items() if k != "point"} == {k: v for k, v in value.items() if k != "point"}
        else:
            assert result[key] == value, key


def test_verify_reports_what_boomgov_verify_reports(paper_run, tmp_path):
    csv_path = str(paper_run / "trajectory.csv")
    result = boomgov.verify(csv_path, SITE)
    same_as_the_command(result, *cli_verify(csv_path, "--site", SITE))
    assert result["status"] == "certified" and result["exit_code"] == 0
    assert result["clear"] and result["certified"] and result["first_intrusion"] is None
    assert [c["name"] for c in result["obstacles"]] == ["wall", "brick", "mason", "ground"]
    assert min(c["load_clearance"] for c in result["obstacles"]) > 0
    assert result["samples"] > 10000

    # The site's boxes as an octree at 0.1 m (a scan's 14 000 voxels would take seconds twice).
    octree = str(tmp_path / "site.bt")
    assert subprocess.run([CLI, "octomap", SITE, "-o", octree, "--resolution", "0.1"], capture_output=True).returncode == 0
    voxels = boomgov.verify(csv_path, SITE, octomap=octree)
    same_as_the_command(voxels, *cli_verify(csv_path, "--site", SITE, "--octomap", octree))
    assert voxels["obstacles"][0]["name"] == "occupied voxels"


def test_verify_an_intrusion_and_samples_too_sparse(paper_run, tmp_path):
    csv_path = str(paper_run / "trajectory.csv")
    # The same trajectory against a site whose pole stands where the load passed (as
    # tests/test_verify_cli.cpp): exit 3, the first intrusion named.
    mason = "{name: mason, min: [1.30, -1.35, -2.20], max: [1.70, -0.95, -0.40]}"
    pole = edited_site(tmp_path / "pole.yaml", mason, mason + "\n  - {name: pole, min: [1.0, -1.45, -1.0], max: [1.3, -1.1, 0.5]}")
    result = boomgov.verify(csv_path, str(pole))
    same_as_the_command(result, *cli_verify(csv_path, "--site", str(pole)))
    assert result["status"] == "intrusion" and result["exit_code"] == 3 and not result["clear"]
    assert result["first_intrusion"]["obstacle"] == "pole" and result["first_intrusion"]["depth"] > 0
    assert result["intruding_samples"] > 0

    # Every 400th sample of the run: clear where sampled, but the samples cannot vouch for the
    # motion between them (exit 4).
    with open(csv_path) as f:
        rows = f.readlines()
    sparse = tmp_path / "sparse.csv"
    sparse.write_text(rows[0] + "".join(rows[1::400]))
    result = boomgov.verify(str(sparse), SITE)
    same_as_the_command(result, *cli_verify(str(sparse), "--site", SITE))
    assert result["status"] == "not_certified" and result["exit_code"] == 4
    assert result["clear"] and not result["certified"] and result["first_uncovered_interval"] is not None


def test_the_documented_verify_example_runs(paper_run, tmp_path):
    out = tmp_path / "clearances.png"
    example = os.path.join(SOURCE, "tools", "python", "examples", "verify_run.py")
    p = subprocess.run([os.sys.executable, example, SITE, str(paper_run / "trajectory.csv"), str(out)],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert out.stat().st_size > 10000
    assert p.stdout.splitlines()[0] == cli_verify(str(paper_run / "trajectory.csv"), "--site", SITE)[1]
    assert "  wall     load " in p.stdout


def test_verify_errors_carry_the_command_lines_message(paper_run, tmp_path):
    csv_path = str(paper_run / "trajectory.csv")
    cells = tmp_path / "cell.csv"
    cells.write_text("t,theta1,theta2,theta3,theta4\n0,0,0,1,1\n0.01,0,zero,1,1\n")
    corrupt = tmp_path / "corrupt.bt"
    corrupt.write_bytes(b"# Octomap OcTree binary file\nid OcTree\nsize 3\nres 0.1\ndata\n\x03")
    for args, octomap, needle in (
        ([str(tmp_path / "none.csv"), SITE], None, "none.csv: cannot open the trajectory"),
        ([str(cells), SITE], None, "cell.csv:3: theta2: not a number: 'zero'"),
        ([csv_path, str(tmp_path / "none.yaml")], None, "none.yaml"),
        ([csv_path, SITE], str(tmp_path / "none.bt"), "none.bt: cannot open"),
        ([csv_path, SITE], str(corrupt), "corrupt.bt: data: truncated"),
    ):
        with pytest.raises(boomgov.Error) as e:
            boomgov.verify(*args, octomap=octomap)
        extra = ["--octomap", octomap] if octomap else []
        message, code = cli_error("verify", args[0], "--site", args[1], *extra)
        assert str(e.value) == message and code == 2
        assert needle in message
