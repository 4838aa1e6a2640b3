# Fig. 2: the Barrel under the homeokinetic controller, C = A = I ("tabula rasa"), no reward.
# From barrel2masses.h's "parameters for nice rolling modes" (docs/model.md §5, §9): range 0.3, z sensors only,
# shell mass 1, steps 2, epsC 0.03, epsA 0.05, rootE 3, no S term; C = I as the paper says (the Dec-2006
# program used 0.5 I). Noise as the Dec-2006 barrel program: s = 0.03, tau = 0.05.
name: fig2_barrel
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
  root_e: 3
noise:
  strength: 0.03
  tau: 0.05
reward:
  type: none
duration: 20m
seed: 0
