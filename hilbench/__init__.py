"""hilbench: a hardware/software-in-the-loop test bench for ROV DP control systems."""

__version__ = "0.1.0"
