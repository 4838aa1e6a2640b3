# Fig. 2: the Barrel under the homeokinetic controller, C = A = I ("tabula rasa"), no reward.
#
# The setup is the Dec-2006 Barrel program (sphericalrobot/main.cpp@6c6cf264; docs/model.md §5, §9) with the
# paper's C = I, chosen by the Barrel study (docs/results/barrel-study/README.md: 7 switches x 8 seeds x 20 min,
# then the servo's constants): range 0.3, z sensors only, shell mass 1, steps 2, epsC 0.03, epsA 0.05, rootE 3,
# no S term; the controller at 25 Hz (control interval 4); the Dec-2006 servo law with its constants (KP 200,
# KI 2, KD 0.3); noise s = 0.03, tau = 0.05; the Dec-2006 hull contact (mu 2, no rolling friction); and no clip
# of v, which entered the code in Oct 2007, after the paper. Why: of all setups the study measured, this one is
# closest to the paper's description of Fig. 2, on the mirrored robot and again on the original's (the study rerun
# on 2026-12-22). Over 8 seeds it rolls after 15 +- 4 s ("after a short time"), reverses between sustained rolling
# in opposite directions 5.5 times per 10 minutes with interval CV 0.013 (the most regular sweep: a limit cycle),
# and C is a scaled rotation to 2.5 % (median residual 0.025 +- 0.003; the paper's "scaled SO(2) structure"), with
# phi running over 8.4 rad in the first 10 minutes. Every setup with the clip of v keeps the residual at 0.2-2.5.
name: fig2_barrel
robot:
  type: barrel
  shell_mass: 1.0
  range: 0.3
  servo:
    variant: pid_2006
    kp: 200
    ki: 2
    kd: 0.3
controller:
  type: homeokinetic
  c_init: 1.0
  model_s: none
  steps: 2
  eps_c: 0.03
  eps_a: 0.05
  root_e: 3
  clip_v: false
noise:
  strength: 0.03
  tau: 0.05
reward:
  type: none
physics:
  control_interval: 4
  contact:
    friction: 2.0
    rolling_friction: 0.0
duration: 20m
seed: 0
