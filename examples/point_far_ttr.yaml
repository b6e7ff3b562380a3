# A harder TTRPoint task: small steps (dt = 0.05) from a far corner, so random exploration
# almost never reaches the goal and the sparse reward gives PPO nothing to learn from.
env:
  id: "ttr_tasks:TTRPoint-v0"
  kwargs: {dt: 0.05, goal: [0.6, 0.6], goal_radius: 0.1, start_low: [-0.9, -0.9], start_high: [-0.6, -0.6]}
state: {source: obs, indices: [0, 1]}
goal_detection: {source: info, key: is_success}
collision_detection: {source: info, key: collision}
transform: {name: ttr, params: {scale: 1.0}}
gamma: 0.99
model: {name: isotropic, params: {dim: 2, max_speed: 1.0}}
grid: {lower: [-1, -1], upper: [1, 1], shape: [41, 41]}
goal: {type: ball, center: [0.6, 0.6], radius: 0.1}
solver: {name: semi_lagrangian, settings: {tol: 1.0e-6, control_samples: 9}}
