# The Sphere under the homeokinetic controller, no reward: the starting point of the paper's Sec. 5.
# Controller and noise as the April-2007 experiment code (reinforcement/main.cpp): C = I, S_D model,
# epsC = epsA = 0.1, rootE 3, coloured noise s = 0.05, tau = 0.25, controller at 50 Hz.
robot:
  type: sphere
controller:
  type: homeokinetic
  c_init: 1.0
  model_s: code_sd
  eps_c: 0.1
  eps_a: 0.1
noise:
  strength: 0.05
  tau: 0.25
reward:
  type: none
duration: 10m
seed: 1
