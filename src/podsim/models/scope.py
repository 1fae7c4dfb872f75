"""What a vibration model keeps and what it leaves out, in one line for its reader.

A view drops bodies, freedoms and elements on purpose (the 4-DOF view has no cushions and no
longitudinal freedoms); results of that view must say so, or they read as the whole pod's.
"""

from __future__ import annotations

from collections import Counter

from podsim.core.kinds import ElementKind
from podsim.models.linear import LinearModel
from podsim.models.views import VIEWS

#: Element kinds in words, plural.
_KIND_WORDS = {ElementKind.CUSHION: "cushions", ElementKind.EDS: "EDS arrays",
               ElementKind.MAGNET: "magnet arrays on links",
               ElementKind.LINK_VERTICAL: "vertical links",
               ElementKind.LINK_LONGITUDINAL: "longitudinal links",
               ElementKind.DRIVE: "drive links"}


def _freedoms(model: LinearModel) -> str:
    """DOF labels grouped by body: 'body heave/pitch, front heave'."""
    groups: dict[str, list[str]] = {}
    for dof in model.dofs:
        prefix = f"{dof.body}_"
        name = dof.label[len(prefix):] if dof.label.startswith(prefix) else dof.label
        groups.setdefault(dof.body, []).append(name)
    if len(groups) == 1:
        return "/".join(next(iter(groups.values())))
    return ", ".join(f"{body} {'/'.join(names)}" for body, names in groups.items())


def scope(model: LinearModel) -> str:
    """One line: the view, its freedoms and elements, and what it leaves out.

    Parameters
    ----------
    model : LinearModel

    Returns
    -------
    str
        For example ``"4dof view (OrcaPod form): body heave/pitch, front heave, rear heave;
        4 EDS arrays, 2 vertical links; no cushions, no longitudinal freedoms"``.
    """
    spec = VIEWS.get(model.view)
    name = f"{model.view} view" + (f" ({spec.description.split(':')[0]})" if spec else "")
    kinds = Counter(el.kind for el in model.elements)
    elements = ", ".join(f"{n} {_KIND_WORDS.get(k, k)}" for k, n in kinds.items())
    missing = []
    if not kinds[ElementKind.CUSHION]:
        missing.append("no cushions")
    if not kinds[ElementKind.EDS] and not kinds[ElementKind.MAGNET]:
        missing.append("no magnets")
    if not any(d.freedom == "x" for d in model.dofs):
        missing.append("no longitudinal freedoms")
    return "; ".join([f"{name}: {_freedoms(model)}", elements, *([", ".join(missing)]
                                                                  if missing else [])])
