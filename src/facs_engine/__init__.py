"""facs-engine: animate a human face from FACS action units."""

__version__ = "0.1.0"
