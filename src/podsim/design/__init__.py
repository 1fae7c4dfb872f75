"""Design files: schemas, loading and saving, validation, presets."""

from podsim.design.intent import Intent
from podsim.design.io import (
    design_hash,
    dumps,
    from_dict,
    load,
    loads,
    preset_names,
    save,
    to_dict,
)
from podsim.design.schema import Design

__all__ = [
    "Design",
    "Intent",
    "design_hash",
    "dumps",
    "from_dict",
    "load",
    "loads",
    "preset_names",
    "save",
    "to_dict",
]
