"""Obstacle avoidance for the tong as a point (the paper's method): a 3-D grid of the
workpiece, ant-colony local paths, a second (shortcutting) optimisation, and
geometric transition points at fixtures."""
