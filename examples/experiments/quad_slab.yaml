# Issue 25's quadrotor goal: does the recipe learn the planar quadrotor behind a slab, given a
# TTR that sees the slab? Layout `slab` of TTRPlanarQuad-v0 closes the straight line from the
# start area to S_g and leaves a 1.6 m gap on the right, which the 1 m wide body fits through
# level (the `blocked` layout's ways round are narrower than the body: docs/results.md,
# finding 9). The TTR is the 4-D point mass (x, v_x, z, v_z) of
# examples/quad_slab_pointmass_ttr.yaml, which has the slab; the decomposed quadrotor TTR
# cannot have it. `quad_slab_narrow` is the first try, kept for the record: its TTR grid's
# velocities stopped at 4 m/s, below what the quadrotor reaches, and the recipe learned to
# climb into the slab (docs/results.md); only the recipe reads phi, so the other rewards
# run on `quad_slab` alone. `quad_slab_pitch` is the second try, after the first's diagnosis:
# the same task with the pitch-aware point mass of examples/quad_slab_pointmass_pitch_ttr.yaml
# (lateral acceleration 2 m/s^2, not 5).
#
# Rewards, fixed before any run on this layout: the recipe (TTR progress, at most
# dt (1 + margin) of TTR per step, the env's +1000 / -400), the distance shaping in the same
# form on (x, z) (`distance_progress`), and the env's sparse reward; both potentials scaled
# by the same rule (scale x mean start potential = the goal reward). PPO as in the paper
# grid, 3 seeds, 150k steps.
#   ttr experiment examples/experiments/quad_slab.yaml --plot     (about an hour on 2 cores)
name: quad_slab
pages: [docs/results.md]
recipe: recipe
total_steps: 150000
eval_every: 15000
eval_episodes: 20
tasks:
  quad_slab: {env: "ttr_tasks:TTRPlanarQuad-v0", kwargs: {layout: slab},
              ttr_config: examples/quad_slab_pointmass_ttr.yaml, n_envs: 8, stratum: blocked}
  quad_slab_pitch: {env: "ttr_tasks:TTRPlanarQuad-v0", kwargs: {layout: slab},
                    ttr_config: examples/quad_slab_pointmass_pitch_ttr.yaml, n_envs: 8, stratum: blocked}
  quad_slab_narrow: {env: "ttr_tasks:TTRPlanarQuad-v0", kwargs: {layout: slab},
                     ttr_config: examples/quad_slab_pointmass_narrow_ttr.yaml, n_envs: 8, stratum: blocked}
rewards:
  recipe: {transform: progress, params: {dt: 0.05, margin: 0.5}, scale_to_goal: true}
  distance_progress: {transform: distance_progress, params: {target: [4.0, 9.0], dims: [0, 2], weights: [1, 1]},
                      scale_to_goal: true}
  sparse: {transform: sparse}
algorithms:
  PPO: {kwargs: {n_steps: 64, batch_size: 256}}
seeds: [0, 1, 2]
grid:
  - {tasks: [quad_slab_narrow], rewards: [recipe], seeds: [0]}
  - {tasks: [quad_slab], rewards: [recipe, distance_progress, sparse], seeds: [0]}
  - {tasks: [quad_slab], rewards: [recipe, distance_progress, sparse], seeds: [1, 2]}
  # the second try, after the first's diagnosis (the point mass pushed sideways at 5 m/s^2
  # without pitching): the recipe on the pitch-aware TTR, the same task, PPO and seeds
  - {tasks: [quad_slab_pitch], rewards: [recipe], seeds: [0, 1, 2]}
