"""The reference DP control system (the thesis's Njord: Kalman-filter observer and PID).

    from hilbench.control.reference import ReferenceDP
    cs = ReferenceDP(); cs.reset(config); out = cs.step(inp)

Blocks, one file each: signal_processing, observer, guidance, controller, allocation,
detection, alarms; configuration in config (ReferenceDPConfig and the vessel tunings).
"""

from hilbench.control.reference.config import ReferenceDPConfig, config_from_parameters
from hilbench.control.reference.system import ReferenceDP

__all__ = ["ReferenceDP", "ReferenceDPConfig", "config_from_parameters"]
