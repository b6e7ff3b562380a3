# TTRPlanarQuad-v0 with a TTR that sees obstacles in the (x, z) plane: a 4-D point mass
# (x, v_x, z, v_z), the first four components of the quadrotor's observation, with a box of
# accelerations (lateral up to 5 m/s^2, vertical from free fall to +1 g above hover: the
# thrust tilts and pushes within what the quadrotor can do) and the quadrotor's linear drag
# (0.25 N s/m on 1.25 kg). The decomposed model of examples/quad_ttr.yaml splits x from z and
# cannot see the blocking slab of layout "blocked"; this one has the arena's walls, the
# ground and both layouts' boxes, grown by 0.35 m for the body. phi ignores the pitch, so it
# is optimistic where the quadrotor must first turn. The goal is S_g on (x, z), any speed.
env:
  id: ttr_tasks:TTRPlanarQuad-v0
  kwargs: {layout: blocked}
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
  lower: [0.0, -4.0, 0.0, -4.0]
  upper: [6.0, 4.0, 11.0, 4.0]
  shape: [31, 17, 51, 17]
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
  # the paper's two boxes and the blocking slab (x 2.6-6.0, z 6.8-7.2), grown by 0.35 m
  - {type: box, lower: [0.15, 5.15], upper: [2.35, 6.85], dims: [0, 2]}
  - {type: box, lower: [4.65, 3.65], upper: [6.35, 5.35], dims: [0, 2]}
  - {type: box, lower: [2.25, 6.45], upper: [6.35, 7.55], dims: [0, 2]}
solver:
  name: semi_lagrangian
  settings: {tol: 1.0e-3, control_samples: 2}
