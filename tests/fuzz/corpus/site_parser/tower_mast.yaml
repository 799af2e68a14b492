# A neighbour's tower-crane mast stands beside our crane, taller than our boom's pivot. The load
# hangs clear of it on the direct swing from the start to the reference; the boom does not: it
# sweeps through the mast 0.5-0.9 m above pivot height. The boom, its hook block and the ballast
# arm are kept clear by their own joint-space images (docs/compiler.md s.1b): the governor lowers
# the boom's pitch along the mast's image and passes inside the mast's radius. Ungoverned, or
# compiled with `compiler: {body_images: false}` (only the load kept clear), the boom strikes the
# mast (tests/test_verify_cli.cpp, docs/verify.md).
# Units: m, kg, s, N m; angles in rad unless written "N deg". Format: docs/formats.md.
format: boomgov-site/1
name: tower_mast
description: A tower-crane mast 1.2 m from the pivot, 1.8 m above it; the boom must pass inside it.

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

controller:          # LQR at theta3 = pi/3: the paper's K
  design_pitch: 60 deg
  weights:
    state: [1e4, 1e4, 1e3, 1e3, 1e3, 1e3, 1e3, 1e3]
    input: [1, 1]

limits:
  pitch: [10 deg, 160 deg]
  swing: 5 deg

ground_z: -2.2
load_radius: 0.0

boom:                # a 10 cm boom, 10 cm clearance; the hook block (inside the boom's capsule end:
  radius: 0.05       # no family of its own) and the ballast arm their own
  clearance: 0.10
  hook_block: {radius: 0.06, clearance: 0.06}
  ballast_arm: {radius: 0.08, clearance: 0.05}

obstacles:
  - {name: mast, min: [0.94, 0.50, -2.20], max: [1.14, 0.70, 1.80]}   # 0.2 m square, azimuth 30 deg

erg:
  k: 30
  eta: 1e-3
  zeta: 10 deg
  delta: 0.09
  governor_period: 0.01

scenarios:
  - name: swing_past_the_mast
    initial_state: [0, 0, 85 deg, 90 deg, 0, 0, 0, 0]
    references:
      - {target: [20 deg, -30 deg], at: 0}
    duration: 150
