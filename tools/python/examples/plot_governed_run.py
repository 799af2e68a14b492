"""Govern the paper's crane through its scenario and plot pitch, yaw and swing (docs/python.md).

    PYTHONPATH=build/python /usr/bin/python3 tools/python/examples/plot_governed_run.py \
        sites/mason_wall.yaml governed_run.png
"""
import math
import sys

import matplotlib

matplotlib.use("Agg")  # files, no window
import matplotlib.pyplot as plt

import boomgov

DEG = 180 / math.pi


def main(site, output):
    artifact = boomgov.compile_site(site)
    governed = boomgov.simulate(artifact, "paper", governor="erg")
    free = boomgov.simulate(artifact, "paper", governor="none")
    swing_limit = artifact.limits["swing"] * DEG

    fig, (angles, swing) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    t = governed["t"]
    angles.plot(t, governed["x"][:, 2] * DEG, label="pitch theta3")
    angles.plot(t, governed["x"][:, 3] * DEG, label="yaw theta4")
    angles.plot(t, governed["applied"][:, 0] * DEG, "--", label="applied v3")
    angles.plot(t, governed["applied"][:, 1] * DEG, "--", label="applied v4")
    angles.set_ylabel("deg")
    angles.legend(loc="best")
    for run, name in ((free, "LQR alone"), (governed, "ERG")):
        swing.plot(run["t"], abs(run["x"][:, :2]).max(axis=1) * DEG, label=name)
    swing.axhline(swing_limit, color="k", linestyle=":", label="swing limit")
    swing.set_xlabel("t [s]")
    swing.set_ylabel("max |theta1|, |theta2| [deg]")
    swing.legend(loc="best")
    fig.suptitle(f"{artifact.site_name}: {len(governed['violations'])} violations governed, "
                 f"{len(free['violations'])} with the LQR alone")
    fig.tight_layout()
    fig.savefig(output, dpi=100)
    reached = [r["time_to_within"] for r in governed["references"]]
    print(f"references reached after {reached} s; peak swing {governed['peak_swing'] * DEG:.2f} deg; wrote {output}")


if __name__ == "__main__":
    main(*sys.argv[1:3])
