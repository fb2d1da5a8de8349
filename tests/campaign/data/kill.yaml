id: kill
title: Eight short samples, for the tests that kill a worker or the campaign
template: hold.yaml
parameters:
  direction: {set: [environment.current.direction], unit: deg}
  speed: {set: [environment.current.speed], unit: m/s}
grid:
  direction: [0, 90, 180, 270]
  speed: [0.2, 0.5]
