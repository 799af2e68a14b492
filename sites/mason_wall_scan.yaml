# The paper's site (sites/mason_wall.yaml) as a scanner sees it: the same crane, limits, governor
# and scenario, but the obstacles come from an OctoMap octree built from a synthetic laser scan of
# the wall, the brick, the mason and the ground (docs/compiler.md, "Scanned sites"). Made by
#   boomgov octomap sites/mason_wall.yaml --scan-from 0.2 -0.6 1.2 --spacing 0.04 --noise 0.005 \
#     --seed 1 --resolution 0.05 --points-out sites/mason_wall_scan.xyz -o sites/mason_wall_scan.bt
# (tests/test_octree.cpp checks that the committed .xyz is what this command writes).
# Units: m, kg, s, N m; angles in rad unless written "N deg". Format: docs/formats.md.
format: boomgov-site/1
name: mason_wall_scan
description: The paper's scenario from a synthetic scan (5 cm octree) instead of boxes.

crane:               # the paper's Table 2; the inertias the paper leaves out, see docs/model.md
  boom_mass: 2.5
  payload_mass: 3.5
  ballast_mass: 6
  boom_length: 2
  rope_length: 1
  ballast_length: 0.5
  gravity: 9.81
  inertia_x: 0.8
  inertia_y: 0.8
  inertia_z: 0.8
  ballast_inertia: 0.125

controller:          # LQR at theta3 = pi/3: reproduces the paper's K exactly
  design_pitch: 60 deg
  weights:
    state: [1e4, 1e4, 1e3, 1e3, 1e3, 1e3, 1e3, 1e3]
    input: [1, 1]

limits:
  pitch: [10 deg, 160 deg]   # pi/18 .. 8 pi/9 (paper eqs 8-9)
  swing: 5 deg               # pi/36 (paper eqs 10-13)

ground_z: -2.2
load_radius: 0.0

# Everything the scan did not see inside the bounds (the inside of the wall, the shadows behind
# it and behind the mason) counts as obstacle. The bounds start one voxel above ground_z: that
# layer is the scanned ground, which ground_z constrains already; they end one voxel above the
# highest surface, so the unobserved sky above the site is not an obstacle.
scan:
  file: mason_wall_scan.bt
  unknown: occupied
  bounds: {min: [0.30, -2.60, -2.15], max: [1.90, 2.60, -0.35]}
  max_boxes: 1000
  name: scan

erg:
  k: 30
  eta: 1e-3
  zeta: 10 deg      # the box site's: one repulsion per obstacle group, so the scan's hundreds of
                    # abutting boxes repel as the wall does (docs/erg.md, docs/compiler.md)
  delta: 0.09
  governor_period: 0.01

scenarios:
  - name: paper
    initial_state: [0, 0, 105 deg, 90 deg, 0, 0, 0, 0]
    references:
      - {target: [59 deg, -48 deg], at: 0}    # over the mason
      - {target: [88 deg, -58 deg], at: 60}   # down in front of him, next to the brick
    duration: 120
