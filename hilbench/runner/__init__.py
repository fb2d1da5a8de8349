"""The pytest plugin that collects and runs YAML test cases, and the run record."""
