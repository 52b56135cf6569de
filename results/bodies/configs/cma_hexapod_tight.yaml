# CMA-ES on the tight hexapod body (results/hexapod/geometry_tight.json: hips 0.5, 0,
# -0.5, reach 0.5; same-side workspaces overlap by half), ordered encoding, fixed beta
# (issue 26, item 1; results/bodies/rounds/02-tight-config.md). The reward is the
# environment's margin (interfering gaits floored at -1); nothing from the oracle. A
# tenth of the issue's budget of 1M env steps (one step = one evaluated gait): the
# pilot (seed 0, beta 0.9) was at the optimum after 16,392.
#   creep baseline cma --config results/bodies/configs/cma_hexapod_tight.yaml --seed 0 --set env.beta=0.85
name: cma_hexapod_tight
algo: cma
seed: 0
total_steps: 131_072
env:
  beta: 0.9
  n_legs: 6
  encoding: ordered
  geometry: {hip_x: [0.5, 0.5, 0.0, 0.0, -0.5, -0.5], reach: 0.5}
log:
  eval_every: 8192
eval:
  figure: false
