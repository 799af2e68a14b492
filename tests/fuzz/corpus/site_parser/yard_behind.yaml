# A storage yard with an obstacle behind the crane: a site container straddles azimuth 180 deg,
# a stack of formwork stands at 90 deg. The maneuvers slew through the back of the crane, so the
# embedding must be right where theta4 wraps (+-180 deg) and over more than a half turn.
# Units: m, kg, s, N m; angles in rad unless written "N deg". Format: docs/formats.md.
format: boomgov-site/1
name: yard_behind
description: Container behind the crane at azimuth 180 deg, formwork stack at 90 deg.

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
load_radius: 0.05

obstacles:
  - {name: container, min: [-2.60, -0.60, -2.20], max: [-1.20, 0.60, -1.00]}
  - {name: formwork,  min: [-0.40, 1.30, -2.20], max: [0.40, 2.10, -1.30], yaw: 15 deg}
  - {name: fence,     min: [1.60, -2.50, -2.20], max: [1.70, 2.50, -1.20]}

erg:
  k: 30
  eta: 1e-3
  zeta: 10 deg      # the paper's "10" read as radians makes every constraint repel everywhere
  delta: 0.09
  governor_period: 0.01

scenarios:
  - name: behind
    initial_state: [0, 0, 80 deg, 140 deg, 0, 0, 0, 0]
    references:
      - {target: [80 deg, 220 deg], at: 0}                 # over the container, through 180 deg
      - {target: [60 deg, 250 deg], after_settled: true}   # up and on round
    duration: 90
  - name: wrap
    initial_state: [0, 0, 75 deg, -150 deg, 0, 0, 0, 0]
    references:
      - {target: [75 deg, 150 deg], at: 0}      # 300 deg the long way round, past the formwork
    duration: 120
