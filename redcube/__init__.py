"""redcube: design, check, draw, document and run embodied-agent control systems."""

__version__ = "0.1.0"
