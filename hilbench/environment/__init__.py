"""Environment: current (Gauss-Markov, eq. 3.20), waves, umbilical (Morison, eq. 3.13-3.15)."""
