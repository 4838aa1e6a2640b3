# Fig. 3: the Sphere guided by the speed reward r = |v|/scale - 1 (paper Sec. 5.1: scale 3; April-2007 code: tanh(|v|/4 - 1)).
# Settings from the April-2007 experiment code (reinforcement/main.cpp, docs/model.md §9); every key not
# set here is the default listed by `gso params`.
name: fig3_speed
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
  type: speed
  # The paper sets the scale so that "for the average velocity of the normal runs the reward is about
  # zero" (Sec. 5.1); its 3 fits its ODE robot. The same rule applied to this robot: the mean of 10 unguided
  # calibration runs (`gso batch scenes/sphere_unguided.yaml --runs 10 --seed0 100`, seeds disjoint from the
  # figure's 0..19) is 1.82 m/s with the momentum integrator's mean-angular-velocity drift (2.24 with its
  # first form, 1.61 with the velocity integrator), so scale = 1.8 (docs/model.md §7).
  scale: 1.8
  offset: 1.0
duration: 60m
output:
  trace_every: 25              # 2 Hz in trace.csv (the summary uses every control step); 3.6 MB per run
seed: 0
