# A site where the plain governor stalls: a tall screen wall stands radially at azimuth 45 deg,
# right between the pick-up (azimuth 0) and the drop-off (azimuth 90) at the same boom pitch.
# The navigation field is local: it drives v straight at the wall's joint-space image and stops
# where its repulsion balances the attraction. The way round is low: with the boom at pitch
# below ~30 deg the load passes inside the wall, close to the mast. The planner-assisted
# governor (boomgov compare / run --governor assisted) finds that way. Format: docs/formats.md.
format: boomgov-site/1
name: screen_wall
description: Tall screen wall between pick-up and drop-off; the way round passes close to the mast.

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

obstacles:
  # 1.2 m .. 2.4 m from the mast along the 45 deg ray, 0.2 m thick, from the ground to 1.2 m.
  - {name: screen, min: [0.673, 1.173, -2.20], max: [1.873, 1.373, 1.20], yaw: 45 deg}

erg:
  k: 30
  eta: 1e-3
  zeta: 10 deg      # the paper's "10" read as radians makes every constraint repel everywhere
  delta: 0.09
  governor_period: 0.01

scenarios:
  - name: round_the_screen
    initial_state: [0, 0, 60 deg, 0 deg, 0, 0, 0, 0]
    references:
      - {target: [60 deg, 90 deg], at: 0}
    duration: 90
