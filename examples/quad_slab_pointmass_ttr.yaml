# TTRPlanarQuad-v0, layout "slab" (a slab across the straight line with a 1.6 m gap on the
# right), with the point-mass TTR of examples/quad_pointmass_ttr.yaml: a 4-D point mass
# (x, v_x, z, v_z), the first four components of the quadrotor's observation, with a box of
# accelerations (lateral up to 5 m/s^2, vertical from free fall to +1 g above hover: the
# thrust tilts and pushes within what the quadrotor can do) and the quadrotor's linear drag
# (0.25 N s/m on 1.25 kg). The decomposed model of examples/quad_ttr.yaml splits x from z and
# cannot see the slab; this one has the arena's walls, the ground, the paper's boxes and
# the slab, grown by 0.35 m for the body. phi ignores the pitch, so it
# is optimistic where the quadrotor must first turn. The goal is S_g on (x, z), any speed.
# The velocity axes reach +-8 m/s (examples/quad_slab_pointmass_narrow_ttr.yaml stopped at 4,
# below the speeds the quadrotor reaches, and the clamped phi rewarded climbing into the slab).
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
    control_lower: [-5.0, 0.0]
    control_upper: [5.0, 19.62]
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
  settings: {tol: 1.0e-3, control_samples: 2}
