# The TTR reward of mpe2's simple_v3 (one agent, one landmark), by config alone
# (docs/pettingzoo.md). The observation is (own velocity, landmark - own position); the
# TTR model is a point moving at up to 1 unit/s, solved in relative coordinates to the
# disk of radius 0.05 round the landmark (the origin). The distance is symmetric, so the
# relative position serves as the state as it is.
model: {name: isotropic, params: {dim: 2, max_speed: 1.0}}
grid: {lower: [-3.0, -3.0], upper: [3.0, 3.0], shape: [121, 121]}
goal: {type: ball, center: [0.0, 0.0], radius: 0.05}
solver: {name: semi_lagrangian}
state: {source: obs, indices: [2, 3]}
goal_detection: {source: ttr_goal}
collision_detection: {source: none}
transform: {name: progress}
