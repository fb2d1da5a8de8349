# Base for the functional tests of Minerva: not collected itself (its name starts with _).
# A test case that `extends:` this gets the vessel, the sea, the start and DP switched on.
category: functional
tags: [minerva]
vessel: minerva-kirkeby-master
environment:
  seabed: {depth: 150}
initial: {north: 0, east: 0, depth: 100, heading: 0}
seed: 1
