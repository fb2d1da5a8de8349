"""YAML test cases: schema, line-numbered loading, events, the acceptance-criteria language."""
