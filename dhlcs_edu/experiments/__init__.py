"""The experiments layer: TOML experiments, the robot experiment, the compare
runner and the benchmarks (the ``dhlcs`` command line sits above every layer, in
:mod:`dhlcs_edu.cli`)."""
