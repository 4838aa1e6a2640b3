# The Sphere with its x mass held at the end of its travel: it rolls a quarter turn until body x points
# down and comes to rest (a check of the mass, servo and contact model).
robot:
  type: sphere
controller:
  type: constant
  motors: [1.0, 0.0, 0.0]
duration: 60s
seed: 1
