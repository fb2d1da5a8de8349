id: minerva-uncertainty
title: Minerva station keeping with the plant's model off by up to 30 %, Monte Carlo
description: >
  The thesis's vessel-parameter uncertainty (section 3.2): the plant's added mass and
  linear and nonlinear damping each multiplied by a factor uniform in [0.7, 1.3], drawn
  from the sample's seed, while the control system keeps the nominal Kirkeby model; the
  current's direction is drawn too. The report gives the pass probability of each
  station-keeping criterion with its 95 % confidence bounds, and which parameter the
  margins follow. 200 samples bound a 100 % pass rate's lower 95 % limit at 0.98.
template: templates/minerva-uncertain.yaml
seed: 20
parameters:
  seed: {set: [seed], description: draws the model factors and the sensors' noise}
  direction: {set: [environment.current.direction], unit: deg}
monte_carlo:
  samples: 200
  draws:
    seed: {integers: [1, 1000000]}
    direction: {uniform: [0, 360]}
keep_logs: {failures: true, worst: 5}
