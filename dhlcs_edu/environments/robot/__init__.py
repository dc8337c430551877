"""The robot: the pymunk world, its sensors, the trainer and the five-LCS controller."""
