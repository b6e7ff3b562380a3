# Wrap the TTRPoint-v0 task by config: isotropic model, goal disk, the paper's TTR reward.
env: {id: "ttr_tasks:TTRPoint-v0"}
state: {source: obs, indices: [0, 1]}
goal_detection: {source: info, key: is_success}
collision_detection: {source: info, key: collision}
transform: {name: ttr, params: {scale: 1.0}}
gamma: 0.99
model: {name: isotropic, params: {dim: 2, max_speed: 1.0}}
grid: {lower: [-1, -1], upper: [1, 1], shape: [41, 41]}
goal: {type: ball, center: [0.6, 0.6], radius: 0.15}
solver: {name: lax_friedrichs, settings: {order: 2, tol: 1.0e-6}}
