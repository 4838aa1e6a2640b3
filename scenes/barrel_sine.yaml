# The Barrel driven open loop: the two masses trace a circle, which rolls the barrel about its axis.
robot:
  type: barrel
  shell_mass: 1.0        # the original barrel experiments
controller:
  type: sine
  amplitude: [1.0, 1.0]
  frequency: [0.3, 0.3]  # Hz
  phase: [1.5707963267948966, 0.0]   # rad: a cosine and a sine
duration: 60s
seed: 1
