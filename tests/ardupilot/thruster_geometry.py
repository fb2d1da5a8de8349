"""The thrust configuration matrix written out from a layout, as a reviewer checks it by
hand (independent of hilbench.vessel's own)."""

from __future__ import annotations

import numpy as np

from hilbench.vessel.thruster_params import PropulsionParams


def allocation(p: PropulsionParams) -> np.ndarray:
    """B with tau = B f: column i is [d_i; r_i x d_i] (unit force along each thruster)."""
    cols = []
    for t in p.thrusters:
        d = np.array(t.direction) / np.linalg.norm(t.direction)
        cols.append(np.concatenate([d, np.cross(np.array(t.position), d)]))
    return np.array(cols).T
