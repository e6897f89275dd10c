"""weldop: offline programming of robot spot-welding cells."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("weldop")  # the one version number: pyproject.toml's, as installed
except PackageNotFoundError:  # a source tree that was never installed
    __version__ = "0+unknown"
