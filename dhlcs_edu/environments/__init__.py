"""Environments the classifier systems learn in: the 6-multiplexer and the robot."""
