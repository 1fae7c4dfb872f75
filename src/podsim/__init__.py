"""podsim: levitation and vibration dynamics of hybrid-levitation hyperloop pods."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("podsim")
except PackageNotFoundError:  # running from a source tree without installation
    __version__ = "0.0.0+unknown"

__all__ = ["__version__"]
