id: small
title: Sixteen short samples (the campaign tests)
template: hold.yaml
seed: 4
parameters:
  direction: {set: [environment.current.direction], unit: deg}
  speed: {set: [environment.current.speed], unit: m/s}
  seed: {set: [seed]}
grid:
  direction: {from: 0, to: 270, step: 90}
  speed: [0.1, 1.5]
monte_carlo:
  samples: 2
  draws:
    seed: {integers: [1, 1000]}
