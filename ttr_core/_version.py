"""The library version, recorded in every TTR artifact and cache key."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("ttr-shaping")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.3.0"
