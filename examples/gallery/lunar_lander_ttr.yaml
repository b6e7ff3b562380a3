# gymnasium's LunarLanderContinuous-v3 wrapped by config alone (docs/gallery.md). The env
# observes a normalised state; the expressions turn it back into metres and metres per
# second (gymnasium's lunar_lander.py: x/10, y/(20/3), vx/5, vy/7.5). The approximate model
# is an upright point lander: the main engine pushes up at up to 17 m/s^2 against the
# moon's 10, the side engines sideways at up to 2.3 m/s^2 (both measured on the env). It
# is decomposed into (x, vx) and (y, vy), combined by max (docs/concepts.md), so each solve
# is 2-D. The goal: resting on the pad. The transform keeps the env's own reward and adds
# potential-based TTR shaping, which leaves the best policy unchanged.
env: {id: LunarLanderContinuous-v3}
state:
  source: expression
  components: ["10 * obs[0]", "5 * obs[2]", "20/3 * obs[1]", "7.5 * obs[3]"]
goal_detection: {source: ttr_goal}
collision_detection: {source: none}
transform: {name: potential, params: {scale: 10.0}}
model:
  name: casadi
  params:
    states: [x, vx, y, vy]
    controls: [side, main]
    f: ["vx", "2.3*side", "vy", "17*main - 10"]
    control_lower: [-1, 0]
    control_upper: [1, 1]
  decomposition: [[0, 1], [2, 3]]
grid: {lower: [-12, -10, -1, -15], upper: [12, 10, 15, 10], shape: [97, 81, 97, 101]}
goal: {type: box, lower: [-2, -1, -0.5, -1.5], upper: [2, 1, 0.5, 0.5]}
solver: {name: semi_lagrangian}
