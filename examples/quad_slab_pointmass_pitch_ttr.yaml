# TTRPlanarQuad-v0, layout "slab", with a pitch-aware point mass: the TTR of
# examples/quad_slab_pointmass_ttr.yaml with the lateral acceleration bounded by 2 m/s^2
# instead of 5. A quadrotor that keeps its height pushes sideways by g tan(pitch), about
# 2 m/s^2 at a 12 degree tilt, and must pitch before it does, so a point mass that can push
# 5 m/s^2 sideways at once is far too optimistic about the way round the slab (docs/results.md,
# "The quadrotor behind a slab it fits past"). This TTR needs more than the semi-Lagrangian
# solver's default 500 sweeps: it converges in 767 (about a minute on 2 cores).
env:
  id: ttr_tasks:TTRPlanarQuad-v0
  kwargs: {layout: slab}
state:
  source: obs
  indices: [0, 1, 2, 3]
goal_detection: {source: info, key: is_success}
collision_detection: {source: info, key: collision}
transform:
  name: progress
  params: {scale: 100.0}
gamma: 0.99
model:
  name: casadi
  params:
    states: [x, vx, z, vz]
    controls: [ax, az]
    f: ["vx", "ax - c*vx", "vz", "az - g - c*vz"]
    constants: {c: 0.2, g: 9.81}
    control_lower: [-2.0, 0.0]     # lateral push of a level-holding quadrotor tilted about 12 degrees
    control_upper: [2.0, 19.62]
grid:
  lower: [0.0, -8.0, 0.0, -8.0]     # speeds to 8 m/s: the quadrotor climbs faster than 4
  upper: [6.0, 8.0, 11.0, 8.0]
  shape: [31, 33, 51, 33]
goal:
  type: box
  lower: [3.5, 8.5]
  upper: [4.5, 9.5]
  dims: [0, 2]
obstacles:
  # the arena: the ground, the ceiling and the side walls, grown by the body
  - {type: box, lower: [-1.0, -1.0], upper: [7.0, 0.35], dims: [0, 2]}
  - {type: box, lower: [-1.0, 10.65], upper: [7.0, 12.0], dims: [0, 2]}
  - {type: box, lower: [-1.0, -1.0], upper: [0.35, 12.0], dims: [0, 2]}
  - {type: box, lower: [5.65, -1.0], upper: [7.0, 12.0], dims: [0, 2]}
  # the paper's two boxes and the slab (x 2.0-4.4, z 6.8-7.2), grown by 0.35 m
  - {type: box, lower: [0.15, 5.15], upper: [2.35, 6.85], dims: [0, 2]}
  - {type: box, lower: [4.65, 3.65], upper: [6.35, 5.35], dims: [0, 2]}
  - {type: box, lower: [1.65, 6.45], upper: [4.75, 7.55], dims: [0, 2]}
solver:
  name: semi_lagrangian
  settings: {tol: 1.0e-3, control_samples: 2, max_sweeps: 1500}
