# The TTR reward of each agent of ttr_tasks.multi_car.MultiCarEnv(num_cars=2), for
# ttr_adapters.pettingzoo.TTRRewardParallel (docs/pettingzoo.md): what all agents share in
# `common`, each agent's own goal in `agents`. The other cars are not in the TTR (a
# one-car model); a collision with one ends the episode with -400 all the same.
common:
  model: {name: dubins, params: {speed: 1.0, max_turn_rate: 1.0}}
  grid: {lower: [-5.0, -5.0, -pi], upper: [5.0, 5.0, pi], shape: [61, 61, 36], periodic: [2]}
  obstacles:
    - {type: box, lower: [-3.22, -0.47], upper: [0.22, 0.47], dims: [0, 1]}
    - {type: box, lower: [2.03, -2.72], upper: [2.97, 0.72], dims: [0, 1]}
    - {type: box, lower: [0.28, 1.78], upper: [1.72, 3.22], dims: [0, 1]}
    - {type: box, lower: [-6.0, -6.0], upper: [6.0, -4.78], dims: [0, 1]}
    - {type: box, lower: [-6.0, 4.78], upper: [6.0, 6.0], dims: [0, 1]}
    - {type: box, lower: [-6.0, -6.0], upper: [-4.78, 6.0], dims: [0, 1]}
    - {type: box, lower: [4.78, -6.0], upper: [6.0, 6.0], dims: [0, 1]}
  solver: {name: semi_lagrangian, settings: {tol: 1.0e-4}}
  state: {source: info, key: state}
  goal_detection: {source: info, key: is_success}
  collision_detection: {source: info, key: collision}
  transform: {name: progress}
agents:
  car_0:
    goal: {type: ball, center: [4.0, 4.0], radius: 0.4, dims: [0, 1]}
  car_1:
    goal: {type: ball, center: [-4.0, 4.0], radius: 0.4, dims: [0, 1]}
