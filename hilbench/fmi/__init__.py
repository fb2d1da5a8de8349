"""FMI and the Open Simulation Platform (docs/fmi.md).

In: a control system delivered as an FMI 2.0 co-simulation FMU, stepped through fmpy at the
control period (`control: {fmu: ...}`; hilbench.fmi.control). Out: the hilbench vessel as an
FMU (pythonfmu) with an OSP-IS OspModelDescription.xml (hilbench.fmi.export), and a test
case's timed faults as a libcosim scenario (hilbench.fmi.scenario).

fmpy, pythonfmu and libcosimpy are the optional extra `hilbench[fmi]`; nothing here imports
them at module level, so the bench runs without them until an FMU is asked for.
"""
