# A building corner with scaffolding: the crane stands in the courtyard, picks a pallet of
# blocks up from the ground and sets them down on the scaffolding deck, past a worker.
# Units: m, kg, s, N m; angles in rad unless written "N deg". Format: docs/formats.md.
format: boomgov-site/1
name: building_corner
description: L-shaped building corner with scaffolding along its face, a pallet and a worker.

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

controller:          # the paper's weights, with K scheduled over the pitch: the maneuvers go below
  design_pitch: 60 deg   # the horizontal boom, where the design-point K is unstable
  weights:
    state: [1e4, 1e4, 1e3, 1e3, 1e3, 1e3, 1e3, 1e3]
    input: [1, 1]
  gain_schedule: {enabled: true}

limits:
  pitch: [10 deg, 160 deg]   # pi/18 .. 8 pi/9 (paper eqs 8-9)
  swing: 5 deg               # pi/36 (paper eqs 10-13)

ground_z: -2.2
load_radius: 0.05

obstacles:
  - {name: building_east,  min: [1.10,  0.30, -2.20], max: [3.00, 3.00, -0.30]}
  - {name: building_north, min: [-1.50, 1.90, -2.20], max: [1.10, 3.00, -0.30]}
  - {name: scaffold_east,  min: [0.80,  0.30, -2.20], max: [1.00, 1.80, -0.90]}
  - {name: scaffold_north, min: [-1.50, 1.60, -2.20], max: [0.80, 1.80, -0.90]}
  - {name: pallet,         min: [-0.90, 0.70, -2.20], max: [-0.40, 1.20, -1.95], yaw: 20 deg}
  - {name: worker,         min: [-0.20, -1.70, -2.20], max: [0.20, -1.30, -0.40]}

erg:
  k: 30
  eta: 1e-3
  zeta: 10 deg      # the paper's "10" read as radians makes every constraint repel everywhere
  delta: 0.09
  governor_period: 0.01

scenarios:
  - name: deliver
    initial_state: [0, 0, 110 deg, 160 deg, 0, 0, 0, 0]   # hooked on beside the pallet
    references:
      - {target: [60 deg, 150 deg], at: 0}                # lift clear of everything
      - {target: [55 deg, 40 deg], after_settled: true}   # over the corner, above the scaffolding
      - {target: [58 deg, 25 deg], after_settled: true}   # down towards the east deck
    duration: 120
  - name: round_the_worker
    initial_state: [0, 0, 58 deg, 25 deg, 0, 0, 0, 0]
    references:
      - {target: [100 deg, -60 deg], at: 0}               # down to the ground on the worker's left
    duration: 90
