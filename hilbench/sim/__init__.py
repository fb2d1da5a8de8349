"""The closed loop: multi-rate scheduling, pacing, and the recorder that produces the log."""
