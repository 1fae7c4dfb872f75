"""Analyses of linear models: modes (more to come: time response, comfort)."""
