# Fig. 4: the Sphere guided by the spin reward r = |w_z|/scale - 1 (paper Sec. 5.2 and code: scale 3).
# Settings from the April-2007 experiment code (reinforcement/main.cpp, docs/model.md §9); every key not
# set here is the default listed by `gso params`.
name: fig4_spin
robot:
  type: sphere
  range: 0.15                  # code: pendularrange 0.15 (paper text: half the radius)
  initial:
    orientation: random        # random initial conditions: the orientation is drawn from the seed
physics:
  contact:
    # The April-2007 program's contact (docs/model.md §3, chosen by its source: bench/sphere-study): the Sphere
    # of substance foam(0.1) on the plastic ground, ODE's soft contact (952 N/m: it sinks 3.4 cm), mu 1.6 with
    # force-dependent slip 0.11 m/(N s), and no rolling torque (the 2012 code's 0.1 N m s is not the paper's);
    # as the continuous-time law it was at the program's dt of 0.01 s: the damper 19.29 N s/m that ODE's
    # implicit row held (9.76 + k x 0.01), the spring at the step's start (foam_2007_04, not ode_foam_2007_04,
    # whose row adds k x dt at any dt). No spin damping (added in August 2007) and the April-2007 servo,
    # pid_2007_04 (defaults).
    preset: foam_2007_04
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
  type: spin
  # The paper sets the scale so that "for the average velocity of the normal runs the reward is about
  # zero" (Sec. 5.1); its 3 fits its ODE robot. The same rule applied to this robot: the mean |w_z| of 10
  # unguided calibration runs (`gso batch scenes/sphere_unguided.yaml --runs 10 --seed0 100`, seeds disjoint
  # from the figure's 0..19) is 4.89 rad/s on the April-2007 contact, so scale = 4.9 (docs/model.md §7).
  scale: 4.9
  offset: 1.0
duration: 60m
output:
  trace_every: 25              # 2 Hz in trace.csv (the summary uses every control step); 3.6 MB per run
seed: 0
