"""The MuJoCo digital twin of the paper's wheelchair, its scenarios, CLI and sinks."""

__version__ = "0.1.0"
