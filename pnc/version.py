"""pnc's version, in one place (pyproject.toml repeats it for the wheel)."""

__version__ = "0.1.0"
