"""Post-processors: one module per robot controller, each writing a Plan's programs."""
