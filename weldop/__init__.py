"""weldop: offline programming of dual-robot spot-welding cells."""

__version__ = "0.1.0"
