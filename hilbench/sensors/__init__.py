"""Sensors that behave like the real ones (thesis 3.2.4, 4.5) and the shared fault pipeline."""
