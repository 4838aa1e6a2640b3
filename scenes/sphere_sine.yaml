# The Sphere of the paper driven open loop by three sines: a calibration and demo scene.
# Every key not given here takes its default; `gso params scenes/sphere_sine.yaml` lists them all.
robot:
  type: sphere
controller:
  type: sine
  amplitude: [0.8, 0.8, 0.8]
  frequency: [0.25, 0.15, 0.2]   # Hz
  phase: [0.0, 1.0, 2.0]         # rad
duration: 90s
seed: 1
