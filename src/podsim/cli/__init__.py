"""The ``podsim`` command line: parses, calls the library, prints. No physics here."""

from podsim.cli.app import app, main

__all__ = ["app", "main"]
