"""Linear vibration models assembled from a design's elements (MODEL.md §1, §7)."""

from podsim.models.linear import LinearModel
from podsim.models.views import VIEWS, build

__all__ = ["VIEWS", "LinearModel", "build"]
