# Fig. 4: the Sphere guided by the spin reward r = |w_z|/3 - 1 (paper Sec. 5.2 and the April-2007 code).
# Settings from the April-2007 experiment code (reinforcement/main.cpp, docs/model.md §9); every key not
# set here is the default listed by `gso params`.
name: fig4_spin
robot:
  type: sphere
  range: 0.15                  # code: pendularrange 0.15 (paper text: half the radius)
  # The April-2007 program's start (docs/model.md §8): upright, body axes on the world's, at rest, C = I; runs
  # differ by their seed only. robot.initial.orientation=random is the variant reported beside it.
  initial:
    orientation: identity
  # The original's slider: the servo drives shell minus mass, a positive motor puts the mass on the negative side
  # of its axis (docs/model.md §1). The default, written here because the figures rest on it.
  slider_sign: shell_minus_mass
physics:
  # The program's step, chosen by convergence (docs/model.md §3, "The figure scenes' step, chosen by
  # convergence"; bench/step-convergence, 40 seeds x 60 min of each figure scene at dt 0.01, 0.005 and 0.0025):
  # mean |v|, mean |w_z| and the fraction of time spinning at dt 0.01 lie within 1.7 standard errors of dt 0.0025
  # in all three scenes. The controller at the program's 50 Hz: 2 steps of 0.01 s.
  dt: 0.01
  control_interval: 2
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
  # The paper's reward, r = |w_z|/3 - 1 (Sec. 5.2), as the April-2007 code had it too.
  scale: 3
  offset: 1.0
duration: 60m
output:
  trace_every: 25              # 2 Hz in trace.csv (the summary uses every control step); 3.6 MB per run
seed: 0
