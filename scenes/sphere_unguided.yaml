# The Sphere of Figs. 3 and 4 without reward: the unguided runs both figures compare against.
# Settings from the April-2007 experiment code (reinforcement/main.cpp, docs/model.md §9); every key not
# set here is the default listed by `gso params`.
name: sphere_unguided
robot:
  type: sphere
  range: 0.15                  # code: pendularrange 0.15 (paper text: half the radius)
  initial:
    orientation: random        # random initial conditions: the orientation is drawn from the seed
controller:
  type: homeokinetic
  c_init: 1.0                  # C = I
  model_s: code_sd             # useSD = true
  eps_c: 0.1
  eps_a: 0.1
  root_e: 3
noise:
  strength: 0.05               # global noise 0.05, ColorUniformNoise(tau = 0.25)
  tau: 0.25
reward:
  type: none
duration: 60m
output:
  trace_every: 25              # 2 Hz in trace.csv (the summary uses every control step); 3.6 MB per run
seed: 0
