"""pytest plugin entry point (registered as `pytest11: hilbench`)."""
