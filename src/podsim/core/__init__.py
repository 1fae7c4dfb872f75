"""The bottom layer every other module may use: errors, constants, units, provenance, JSON and
atomic file writing. Nothing here imports the rest of podsim."""
