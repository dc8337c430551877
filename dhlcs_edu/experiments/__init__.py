"""The experiments layer: TOML experiments, the robot experiment, the compare
runner, the command line and the benchmarks."""
