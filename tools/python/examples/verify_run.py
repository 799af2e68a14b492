"""Verify a run against its site as `boomgov verify` does and chart each part's closest approach
per obstacle (docs/python.md). Exits with the command's status: 0 certified, 3 an intrusion,
4 not certified.

    build/tools/boomgov run sites/mason_wall.yaml -o out/run
    PYTHONPATH=build/python /usr/bin/python3 tools/python/examples/verify_run.py \
        sites/mason_wall.yaml out/run/trajectory.csv clearances.png
"""
import sys

import matplotlib

matplotlib.use("Agg")  # files, no window
import matplotlib.pyplot as plt
import numpy as np

import boomgov

PARTS = ("load", "rope", "boom", "ballast_arm")


def main(site, trajectory, output):
    report = boomgov.verify(trajectory, site)
    print(report["summary"])
    names = [o["name"] for o in report["obstacles"]]
    fig, ax = plt.subplots(figsize=(8, 4))
    width = 0.8 / len(PARTS)
    for k, part in enumerate(PARTS):
        # None: the part never came near enough to be measured (a body without radius, say).
        values = [o[part + "_clearance"] if o[part + "_clearance"] is not None else np.nan for o in report["obstacles"]]
        ax.bar(np.arange(len(names)) + k * width, values, width, label=part.replace("_", " "))
    ax.axhline(0.0, color="k", linewidth=0.8)
    ax.set_xticks(np.arange(len(names)) + 0.4 - width / 2, names)
    ax.set_ylabel("closest approach [m]")
    ax.set_title(f"{report['status']}: {report['samples']} samples, {report['intruding_samples']} inside")
    ax.legend(loc="best")
    fig.tight_layout()
    fig.savefig(output, dpi=100)
    for o in report["obstacles"]:
        x, y, z = o["load_at"]
        print(f"  {o['name']:<8} load {o['load_clearance']:.3f} m at t = {o['load_time']:.2f} s, ({x:.2f}, {y:.2f}, {z:.2f}) m")
    return report["exit_code"]


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:4]))
