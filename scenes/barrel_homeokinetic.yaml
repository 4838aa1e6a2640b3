# The Barrel under the homeokinetic controller, no reward: the setup of the paper's Sec. 4 / Fig. 2,
# after barrel2masses.h's "parameters for nice rolling modes": C = A = I (paper), no S term,
# steps 2, epsC 0.03, epsA 0.05, range 0.3; noise as the Dec-2006 barrel (s = 0.03, tau = 0.05).
robot:
  type: barrel
  shell_mass: 1.0
  range: 0.3
controller:
  type: homeokinetic
  c_init: 1.0
  model_s: none
  steps: 2
  eps_c: 0.03
  eps_a: 0.05
noise:
  strength: 0.03
  tau: 0.05
reward:
  type: none
duration: 10m
seed: 1
