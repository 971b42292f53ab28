"""The ``verify`` command: the claim registry of the paper, the audit, and its reports."""

__all__ = ["__version__"]

__version__ = "0.1.0"
