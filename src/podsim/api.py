"""The façade: one function per thing a user wants, accepting what a user naturally has.

A *design* argument may be a preset name, a path to a TOML file, an intent (sized on the fly)
or an explicit :class:`~podsim.design.schema.Design`; where a model is wanted, a design (its
equilibrium is solved) or an :class:`~podsim.equilibrium.Equilibrium` does too. Anything else
raises :class:`TypeError` naming what the function wants. Bad values raise
:class:`~podsim.core.errors.DesignError` (the design's content) or
:class:`~podsim.core.errors.ArgumentError` (an argument such as a time step or a view name).

The names are re-exported by :mod:`podsim` itself (``podsim.solve_equilibrium(...)`` and so
on).
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

from podsim.assembly.feasibility import design_problems, intent_problems
from podsim.core.errors import ArgumentError, DesignError, Problem
from podsim.design.intent import Intent
from podsim.design.io import load as _load_file
from podsim.design.schema import Design
from podsim.equilibrium import Equilibrium
from podsim.equilibrium import solve as _solve
from podsim.sizing import size as _size

if TYPE_CHECKING:
    import xarray

    from podsim.analysis.batch import BatchResult
    from podsim.analysis.envelope import SpeedEnvelope
    from podsim.analysis.maneuvers import Profile
    from podsim.analysis.modal import ModalResult
    from podsim.analysis.passengers import Points
    from podsim.analysis.speed_stability import SpeedStability
    from podsim.analysis.track import FrequencyResponse, Stationary
    from podsim.analysis.varying import SpeedComparison
    from podsim.core.progress import ProgressCallback
    from podsim.fitness.verdict import Verdict
    from podsim.guideway import RationalSpectrum, TrackProfile
    from podsim.models.linear import LinearModel
    from podsim.models.nonlinear import NonlinearModel
    from podsim.sizing import SizingReport
    from podsim.verify.compare import Verification

#: What a *design* argument may be.
DesignLike = str | os.PathLike[str] | Design | Intent
_WANTS = "a preset name, a path to a TOML file, an Intent or a Design"


def _object(design: Any, wants: str = _WANTS) -> Design | Intent:
    if isinstance(design, str | os.PathLike):
        return _load_file(design)
    if isinstance(design, Design | Intent):
        return design
    raise TypeError(f"expected {wants}, not {type(design).__name__}")


def load(design: str | os.PathLike[str]) -> Design | Intent:
    """A built-in preset by name or a TOML file by path, validated.

    Parameters
    ----------
    design : str or path
        A preset name (``podsim design list``) or a file.

    Returns
    -------
    Design or Intent
        What the file describes. Loading checks types, units, references and geometry; the
        physics rules (levitation, tube fit) are :func:`validate`'s.

    Raises
    ------
    TypeError
        When ``design`` is not a string or path.
    DesignError
        Naming every broken rule.

    Examples
    --------
    >>> import podsim
    >>> podsim.load("industrial-pod").kind
    'intent'
    """
    if not isinstance(design, str | os.PathLike):
        raise TypeError(f"expected a preset name or a path, not {type(design).__name__}")
    return _load_file(design)


def explicit(design: DesignLike) -> tuple[Design, Intent | None]:
    """The explicit design and the intent it was sized from (None for an explicit design).

    Parameters
    ----------
    design : str, path, Intent or Design
        What to resolve; an intent is sized.

    Returns
    -------
    (Design, Intent or None)

    Raises
    ------
    TypeError
        When ``design`` is none of the accepted kinds.
    DesignError
        When the file is invalid or the intent cannot be sized.

    Examples
    --------
    >>> import podsim
    >>> design, intent = podsim.explicit("industrial-pod")
    >>> len(design.cushions), intent.name
    (20, 'industrial-pod')
    """
    obj = _object(design)
    if isinstance(obj, Intent):
        return _size(obj), obj
    return obj, None


def size(design: DesignLike) -> Design:
    """The explicit design of an intent (MODEL.md §5); an explicit design is returned as is.

    Parameters
    ----------
    design : str, path, Intent or Design

    Returns
    -------
    Design

    Raises
    ------
    TypeError
        When ``design`` is none of the accepted kinds.
    DesignError
        Naming what cannot be sized (a pressure too low, arrays that do not fit, ...).

    Examples
    --------
    >>> import podsim
    >>> design = podsim.size("industrial-pod")
    >>> round(design.total_mass)
    26000
    """
    return explicit(design)[0]


def sizing_report(design: DesignLike) -> SizingReport:
    """The preliminary-sizing numbers (MODEL.md §5): supply and pad pressures, air mass flow
    against Hyperloop Alpha's budget, magnet arrays and EDS share, transition speed, tube fit.

    Parameters
    ----------
    design : str, path, Intent or Design
        An intent is sized first, and the report then also says how many cushions of its pad
        Alpha's supply pressure would need.

    Returns
    -------
    SizingReport
        ``rows`` (key, label, value, unit) and ``warnings``.

    Raises
    ------
    TypeError
        When ``design`` is none of the accepted kinds.
    DesignError
        When the file is invalid or the intent cannot be sized.

    Examples
    --------
    >>> import podsim
    >>> rows = {r.key: r for r in podsim.sizing_report("industrial-pod").rows}
    >>> rows["cushion_count"].value, rows["fits_tube"].value
    (20, True)
    """
    from podsim.sizing import report

    explicit_design, intent = explicit(design)
    return report(explicit_design, intent)


def validate(design: DesignLike) -> Design | Intent:
    """Every rule a design or intent must meet, the physics ones included.

    Beyond what loading checks (types, units, references, geometry), an intent must be
    sizable (:func:`size` succeeds and its sized design can levitate) and a design must carry
    its weight at some gap and fit its tube (:mod:`podsim.assembly.feasibility`).

    Parameters
    ----------
    design : str, path, Intent or Design

    Returns
    -------
    Design or Intent
        The object, unchanged, when it passes.

    Raises
    ------
    TypeError
        When ``design`` is none of the accepted kinds.
    DesignError
        Naming every rule that fails, with its field, value and rule.

    Examples
    --------
    >>> import podsim
    >>> podsim.validate("asymmetric-pod").name
    'asymmetric-pod'
    """
    obj = _object(design)
    if isinstance(obj, Intent):
        problems = intent_problems(obj)
        if problems:
            raise DesignError(problems, f"intent '{obj.name}'")
        _size(obj)  # raises a DesignError naming what cannot be sized
        return obj
    problems = design_problems(obj)
    if problems:
        raise DesignError(problems, f"design '{obj.name}'")
    return obj


def solve_equilibrium(design: DesignLike) -> Equilibrium:
    """Static trim with the nonlinear force laws, every element linearised (MODEL.md §6).

    Parameters
    ----------
    design : str, path, Intent or Design

    Returns
    -------
    Equilibrium
        Heave, pitch, roll and each cushion's and array's gap, force, stiffness and damping.

    Raises
    ------
    TypeError
        When ``design`` is none of the accepted kinds.
    DesignError
        When the design cannot levitate at any gap.
    SolverError
        When the trim does not converge.

    Examples
    --------
    >>> import podsim
    >>> eq = podsim.solve_equilibrium("industrial-pod")
    >>> bool(abs(eq.residual[0]) < 1e-6 * eq.weight)
    True
    """
    return _solve(explicit(design)[0])


def _equilibrium_of(source: Any) -> Equilibrium:
    if isinstance(source, Equilibrium):
        return source
    return solve_equilibrium(_object(source, _WANTS + " or an Equilibrium"))


def linear_model(source: DesignLike | Equilibrium, view: str = "3dof", *,
                 geometric: bool = True, cushions: str = "dynamic") -> LinearModel:
    """A linear vibration model, a view of the design about its equilibrium (MODEL.md §7).

    Parameters
    ----------
    source : str, path, Intent, Design or Equilibrium
    view : {"3dof", "4dof", "7dof"}
        Heave-pitch-roll rigid pod; the OrcaPod form; the half vehicle with magnet modules.
    geometric : bool
        Include the stiffness of the static forces turning with the body.
    cushions : {"dynamic", "quasi-static"}
        "dynamic": the plenum cushions keep their pressure states, so their stiffness and
        damping are K(i omega) at every frequency (MODEL.md §12); "quasi-static": each
        cushion is the spring-damper K(0), dK/ds(0). Mounted pads have their own heave
        freedom in both.

    Returns
    -------
    LinearModel
        M, C, K (mechanical, quasi-static), the internal states, the maneuver load vector b,
        DOF labels and the operating point; its motion is ``state_space()``.

    Raises
    ------
    TypeError
        When ``source`` is none of the accepted kinds.
    ArgumentError
        For an unknown view or cushion option.

    Examples
    --------
    >>> import podsim
    >>> podsim.linear_model("industrial-pod", "7dof").labels[:3]
    ['body_surge', 'body_heave', 'body_pitch']
    """
    from podsim.models.views import build

    return build(_equilibrium_of(source), view, geometric=geometric, cushions=cushions)


def nonlinear_model(source: DesignLike | Equilibrium, view: str = "7dof") -> NonlinearModel:
    """The time model that keeps the cushion and EDS force laws (large gap and speed changes).

    Parameters
    ----------
    source : str, path, Intent, Design or Equilibrium
    view : {"3dof", "7dof"}

    Returns
    -------
    NonlinearModel
        For :func:`simulate`; it stops at a touchdown.

    Raises
    ------
    TypeError
        When ``source`` is none of the accepted kinds.
    ArgumentError
        For an unsupported view.

    Examples
    --------
    >>> import podsim
    >>> podsim.nonlinear_model("industrial-pod").view
    '7dof'
    """
    from podsim.models.nonlinear import build_nonlinear

    return build_nonlinear(_equilibrium_of(source), view)


def _model_of(source: Any, view: str, cushions: str = "dynamic") -> Any:
    from podsim.models.linear import LinearModel
    from podsim.models.nonlinear import NonlinearModel

    if isinstance(source, LinearModel | NonlinearModel):
        return source
    if isinstance(source, Equilibrium | Design | Intent | str | os.PathLike):
        return linear_model(source, view, cushions=cushions)
    raise TypeError(f"expected a LinearModel, a NonlinearModel, an Equilibrium or "
                    f"{_WANTS}, not {type(source).__name__}")


def modes(source: Any, view: str = "3dof", *, cushions: str | None = None) -> ModalResult:
    """Natural frequencies, damping ratios and mode shapes (MODEL.md §8).

    Parameters
    ----------
    source : LinearModel, Equilibrium, Design, Intent, str or path
        A model, or anything :func:`linear_model` accepts (then ``view`` is built).
    view : {"3dof", "4dof", "7dof"}
        The view to build when ``source`` is not a model.
    cushions : {"dynamic", "quasi-static", "both"}, optional
        How the cushions enter the model built from ``source`` (default "dynamic"; see
        :func:`linear_model`); "both": the dynamic modes with the quasi-static ones attached
        (``ModalResult.quasi_static``, ``ModalResult.comparison()``). Not with a model as
        ``source`` (it has its option already).

    Returns
    -------
    ModalResult
        One entry per mode, ascending in frequency; the internal (pressure) modes.

    Raises
    ------
    TypeError
        When ``source`` is none of the accepted kinds.
    ArgumentError
        For an unknown cushion option, or one that a given model cannot follow.

    Examples
    --------
    >>> import podsim
    >>> [m.description for m in podsim.modes("industrial-pod").modes][0]
    'pure roll'
    """
    from podsim.analysis.modal import compare
    from podsim.analysis.modal import modes as _modes
    from podsim.models.linear import CUSHION_OPTIONS, LinearModel

    allowed = (*CUSHION_OPTIONS, "both")
    if cushions is not None and cushions not in allowed:
        raise ArgumentError(Problem("cushions", cushions, f"must be one of {', '.join(allowed)}"))
    if _is_model(source):
        if cushions is not None:
            raise ArgumentError(Problem("cushions", cushions, "is fixed by the model given; "
                                        "pass a design (or its equilibrium) to choose it or "
                                        "to compare both"))
        if not isinstance(source, LinearModel):
            raise TypeError("modes need a linear model, not a NonlinearModel")
        return _modes(source)
    if cushions != "both":
        return _modes(_model_of(source, view, cushions or "dynamic"))
    eq = _equilibrium_of(source)
    return compare(linear_model(eq, view, cushions="dynamic"),
                   linear_model(eq, view, cushions="quasi-static"))


def simulate(source: Any, profile: Profile, *, view: str = "7dof", nonlinear: bool = False,
             t_end: float | None = None, dt: float | None = None,
             solver: str | None = None, cushions: str = "dynamic", allow_unstable: bool = False,
             passengers: Points | None = None) -> xarray.Dataset:
    """The response to a maneuver, from rest at equilibrium (MODEL.md §9).

    Parameters
    ----------
    source : LinearModel, NonlinearModel, Equilibrium, Design, Intent, str or path
        A model, or anything :func:`linear_model` accepts (then ``view`` is built, or its
        nonlinear model with ``nonlinear=True``).
    profile : Profile
        From :mod:`podsim.maneuvers` (``constant``, ``linear``, ``scurve``, ``table``, ...).
    view : {"3dof", "4dof", "7dof"}
    nonlinear : bool
        Keep the force laws (when ``source`` is not already a model).
    t_end : float, optional
        Simulated time [s]; default 1.5 T.
    dt : float, optional
        Output step [s]; default 20 samples per period of the highest mode.
    solver : {"exact", "ode", "lsoda"}, optional
        Default: exact for linear models, LSODA for nonlinear ones.
    cushions : {"dynamic", "quasi-static"}
        How the cushions enter the linear model built from ``source`` (see
        :func:`linear_model`); ignored for a model given and for a nonlinear run.
    allow_unstable : bool
        The operating point's eigenvalues are checked first
        (:mod:`podsim.analysis.stability`; a nonlinear model at its linearisation) and an
        unstable one is refused; True runs it anyway and marks the run unstable (attributes
        ``stable`` = 0, ``stability``, ``growing_modes``).
    passengers : mapping of str to (x, y, z), optional
        Passenger points in the design frame [m], whose acceleration and jerk the measures
        report; default the cabin's front, middle and rear
        (:func:`podsim.analysis.passengers.cabin_points`) when ``source`` is a design (none
        for a model, which does not know its envelope).

    Returns
    -------
    xarray.Dataset
        Every DOF, gap and element force against time, with provenance attributes and the
        stability mark.

    Raises
    ------
    TypeError
        When ``source`` or ``profile`` is of the wrong kind.
    ArgumentError
        For a bad time step, end time or solver.
    UnstableError
        (a :class:`~podsim.core.errors.DesignError`, from :mod:`podsim.analysis.stability`)
        For an unstable operating point without ``allow_unstable``, naming each growing mode.

    Examples
    --------
    >>> import podsim
    >>> brake = podsim.maneuvers.constant(4.903325, 10.0, braking=True)
    >>> run = podsim.simulate("industrial-pod", brake, t_end=1.0, dt=0.01)
    >>> run.sizes["time"]
    101
    """
    from podsim.analysis.maneuvers import Profile
    from podsim.analysis.passengers import cabin_points
    from podsim.analysis.simulation import simulate_checked

    if not isinstance(profile, Profile):
        raise TypeError(f"profile must be a podsim.maneuvers Profile, not "
                        f"{type(profile).__name__}")
    if isinstance(source, Design | Intent | str | os.PathLike):
        source = _equilibrium_of(source)  # solved once; it also gives the cabin's points
    if nonlinear and not _is_model(source):
        model = nonlinear_model(source, view)
    else:
        model = _model_of(source, view, cushions)
    if passengers is None and isinstance(source, Equilibrium):
        passengers = cabin_points(source.design)
    return simulate_checked(model, profile, t_end=t_end, dt=dt, solver=solver,
                            allow_unstable=allow_unstable, points=passengers)


def simulate_batch(sources: Any, profiles: Any, *, view: str = "7dof",
                   cushions: str = "dynamic", t_end: float | None = None,
                   dt: float | None = None, measures: Sequence[str] | None = None,
                   traces: bool = False, jobs: int = 1, progress: ProgressCallback | None = None,
                   allow_unstable: bool = False) -> BatchResult:
    """Many maneuvers on one or more designs in one call: every run's measures, in bounded
    memory (:mod:`podsim.analysis.batch`).

    Parameters
    ----------
    sources : a LinearModel, Equilibrium, Design, Intent, str or path, or a list of them
        The designs (each built as ``view`` when not a model); all with the same DOFs.
    profiles : Profile or list of Profile
        The maneuvers; every design runs every profile (design-major order).
    view : {"3dof", "4dof", "7dof"}
        The view to build when a source is not a model.
    cushions : {"dynamic", "quasi-static"}
        How the cushions enter the models built (see :func:`linear_model`).
    t_end, dt : float, optional
        As :func:`simulate` takes them.
    measures : list of str, optional
        Which of ``podsim.analysis.batch.MEASURES`` to reduce; default all.
    traces : bool
        Also keep every run's outputs against time (memory grows with runs x steps).
    jobs : int
        Threads working on chunks of runs at once (>= 1); the results do not depend on it.
    progress : callable, optional
        Called with a :class:`~podsim.core.progress.Progress` after each chunk.
    allow_unstable : bool
        As :func:`simulate` takes it.

    Returns
    -------
    BatchResult
        ``dataset`` (an ``xarray.Dataset`` with a ``run`` dimension) and ``stability``.

    Raises
    ------
    TypeError
        When a source is none of the accepted kinds.
    ArgumentError
        For a bad argument (naming it, its value and the rule), or a nonlinear model.
    UnstableError
        For an unstable operating point without ``allow_unstable``.

    Examples
    --------
    >>> import podsim
    >>> runs = [podsim.maneuvers.constant(a, 2.0) for a in (1.0, 2.0)]
    >>> podsim.simulate_batch("industrial-pod", runs, view="3dof", t_end=3.0).runs
    2
    """
    from podsim.analysis.batch import MEASURES
    from podsim.analysis.batch import simulate_batch as _batch

    listed = sources if isinstance(sources, list | tuple) else [sources]
    models = [_model_of(s, view, cushions) for s in listed]
    return _batch(models, profiles, t_end, dt, measures=MEASURES if measures is None
                  else measures, traces=traces, jobs=jobs, progress=progress,
                  allow_unstable=allow_unstable)


def _is_model(source: Any) -> bool:
    from podsim.models.linear import LinearModel
    from podsim.models.nonlinear import NonlinearModel

    return isinstance(source, LinearModel | NonlinearModel)


def run_verification(source: DesignLike | Equilibrium, view: str = "3dof") -> Verification:
    """The paper's Table 2 check: our modes against MuJoCo's and a Kane's-method model.

    Parameters
    ----------
    source : str, path, Intent, Design or Equilibrium
    view : {"3dof", "7dof"}

    Returns
    -------
    Verification
        Per-mode frequencies, relative errors and MACs, the time-response agreement, and
        whether every target is met (``.passed``).

    Raises
    ------
    TypeError
        When ``source`` is none of the accepted kinds.
    MissingDependency
        Without MuJoCo or sympy (the ``verify`` extra).

    Examples
    --------
    >>> import podsim
    >>> podsim.run_verification("industrial-pod").passed  # doctest: +SKIP
    True
    """
    from podsim.verify.compare import verify as _verify

    return _verify(_equilibrium_of(source), view)


def check(design: DesignLike, criteria: str | os.PathLike[str] | Mapping[str, Any] | None = None,
          *, twin: DesignLike | None = None, jobs: int = 1,
          progress: ProgressCallback | None = None) -> Verdict:
    """Is the pod fit to run? Every criterion of the criteria file judged on the design.

    The design is measured once: its trim (load reserve, k h / F and pressure ratio of every
    cushion, compressor power of the cushion air, magnetic drag power, tube clearance), the
    smallest modal damping ratio of the 7-DOF view from lift-off to cruise speed, and the
    smallest cushion and magnet gaps over the default maneuvers (accelerating and braking x
    cruise, constant, linear and S-curve, 0.5 g mean over 10 s, to 15 s) on the nonlinear
    model (skipped when the gap criteria are off). The values are then judged against the
    criteria (:mod:`podsim.fitness`).

    Parameters
    ----------
    design : str, path, Intent or Design
    criteria : path or mapping, optional
        A criteria file (TOML) or its content, overriding any subset of the shipped defaults
        (``podsim/fitness/criteria.toml``); None: the defaults.
    twin : str, path, Intent or Design, optional
        The same pod with the other cushion law (reduced-order network or CFD lift map),
        measured too: its cushion-dependent values are shown beside the design's, the
        cushion-model uncertainty. ``"auto"``: the built-in twin of a preset given by name
        (``industrial-pod`` and ``industrial-pod-cfd`` are each other's, and so are
        ``industrial-pod-v1`` and ``industrial-pod-v1-cfd``). None: not assessed.
    jobs : int
        Worker processes for the nonlinear maneuvers (>= 1).
    progress : callable, optional
        Called with a :class:`~podsim.core.progress.Progress` at each step.

    Returns
    -------
    Verdict
        ``outcome`` ('PASS', 'FAIL' or 'INCOMPLETE'), ``reasons`` in words and every check
        with its value, limit, margin and source.

    Raises
    ------
    TypeError
        When ``design`` or ``twin`` is none of the accepted kinds.
    ArgumentError
        For a bad criteria file (naming the key, the value and the rule), a bad ``jobs`` or
        ``twin="auto"`` for a design without a built-in twin.
    DesignError
        When the design cannot levitate at its speed.

    Examples
    --------
    The full check of the reference pod (minutes: it runs the nonlinear maneuvers):

    >>> import podsim
    >>> podsim.check("industrial-pod").outcome  # doctest: +SKIP
    'PASS'

    The trim and damping criteria alone, with the criteria that need the maneuvers and the
    cruise over the guideway turned off (seconds):

    >>> off = ("cushion_gap", "magnet_gap", "comfort_vertical", "comfort_total",
    ...        "comfort_nmv", "guideway_gap", "guideway_comfort")
    >>> verdict = podsim.check("industrial-pod-v1", {name: {"on": False} for name in off})
    >>> verdict.outcome, [c.criterion for c in verdict.checks if c.passed is False][:2]
    ('FAIL', ['load_reserve', 'stiffness_ratio'])
    >>> sorted({c.criterion for c in verdict.checks} & set(off))
    []
    """
    from podsim.core.errors import ArgumentError, Problem
    from podsim.fitness.criteria import load_criteria
    from podsim.fitness.run import CUSHION_TWINS, check_design, twin_of

    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise ArgumentError(Problem("jobs", jobs, "must be a whole number >= 1"))
    crit = load_criteria(criteria)
    explicit_design = explicit(design)[0]
    other: Any = twin
    if isinstance(twin, str) and twin == "auto":
        other = twin_of(design)
        if other is None:
            raise ArgumentError(Problem("twin", twin, "has no built-in twin for this design; "
                                        "built-in twins: " + ", ".join(CUSHION_TWINS)))
    twin_design = None if other is None else explicit(other)[0]
    return check_design(explicit_design, crit, twin=twin_design, jobs=jobs, progress=progress)


def speed_envelope(design: DesignLike, *, cushion_gap: float | None = None,
                   magnet_gap: float | None = None, max_speed: float | None = None,
                   samples: int = 25, tol: float | None = None) -> SpeedEnvelope:
    """Lift-off speed and levitation range: the trim solved at each speed up to ``max_speed``
    (:mod:`podsim.analysis.envelope`).

    Parameters
    ----------
    design : str, path, Intent or Design
    cushion_gap, magnet_gap : float, optional
        Smallest gaps that count as levitating [m]; default 0.5 mm and 5 mm.
    max_speed : float, optional
        Upper end of the speeds examined [m/s]; default 1.2 x the design's speed.
    samples : int
        Evenly spaced speeds in [0, max_speed] for the curves (default 25).
    tol : float, optional
        Bisection tolerance on the lift-off speed [m/s]; default 0.05 m/s.

    Returns
    -------
    SpeedEnvelope
        ``liftoff_speed`` (None when the pod never levitates), the range and every sample's
        gaps, EDS share and drag.

    Raises
    ------
    TypeError
        When ``design`` is none of the accepted kinds.
    DesignError
        When the file is invalid or the intent cannot be sized.
    ArgumentError
        For a gap, speed, sample count or tolerance out of range.

    Examples
    --------
    >>> import podsim
    >>> env = podsim.speed_envelope("industrial-pod-v1", samples=5, tol=1.0)
    >>> env.levitates, 20.0 < env.liftoff_speed < 40.0
    (True, True)
    """
    from podsim.analysis import envelope

    return envelope.speed_envelope(
        explicit(design)[0],
        envelope.CUSHION_GAP if cushion_gap is None else cushion_gap,
        envelope.MAGNET_GAP if magnet_gap is None else magnet_gap,
        max_speed, samples, envelope.TOLERANCE if tol is None else tol)


# -- speed-varying EDS during maneuvers --------------------------------------------------------
def compare_speed_models(design: DesignLike, *, liftoff_speed: float | None = None,
                         mean_accel: float | None = None, dt: float = 0.01,
                         profiles: Sequence[str] = ("constant", "scurve"),
                         maneuvers: Sequence[str] = ("braking", "accelerating"),
                         models: Sequence[str] | None = None) -> SpeedComparison:
    """Fixed against speed-varying EDS over a brake from cruise to the lift-off speed and an
    acceleration from it back to cruise (:func:`podsim.analysis.varying.compare_speed_models`).

    Parameters
    ----------
    design : str, path, Intent or Design
    liftoff_speed : float, optional
        v_lo [m/s]; default the speed envelope's (:func:`speed_envelope`, 9 samples, to
        0.5 m/s).
    mean_accel : float, optional
        Mean |a| [m/s^2]; default 0.5 g.
    dt : float
        Output step [s] (default 10 ms).
    profiles : sequence of {"constant", "scurve"}
    maneuvers : sequence of {"braking", "accelerating"}
    models : sequence of str, optional
        Among :data:`podsim.analysis.varying.SPEED_MODELS` (default all four).

    Returns
    -------
    SpeedComparison
        One :class:`~podsim.analysis.varying.SpeedRun` per maneuver, profile and model:
        smallest cushion and magnet gaps (where, when), peak passenger accelerations, peak
        EDS force change, touchdowns, wall time.

    Raises
    ------
    TypeError
        When ``design`` is none of the accepted kinds.
    DesignError
        When the pod does not levitate at any speed up to cruise (no lift-off speed).
    ArgumentError
        For a bad lift-off speed, acceleration, step, profile, maneuver or model.

    Examples
    --------
    >>> import podsim
    >>> cmp = podsim.compare_speed_models("industrial-pod-v1", liftoff_speed=330.0,
    ...                                   profiles=["constant"], maneuvers=["braking"],
    ...                                   models=["linear-fixed", "ltv"])
    >>> [r.model for r in cmp.runs]
    ['linear-fixed', 'ltv']
    """
    from podsim.analysis import envelope, varying
    from podsim.analysis.maneuvers import DEFAULT

    explicit_design = explicit(design)[0]
    eq = _solve(explicit_design)
    if liftoff_speed is None:
        env = envelope.speed_envelope(explicit_design, envelope.CUSHION_GAP,
                                      envelope.MAGNET_GAP, None, 9, 0.5)
        if env.liftoff_speed is None:
            raise DesignError(Problem("operating.speed", eq.parts.speed, "the pod does not "
                                      "levitate at any speed up to 1.2 x it, so there is no "
                                      "lift-off speed to brake to"), explicit_design.name)
        liftoff_speed = env.liftoff_speed
    return varying.compare_speed_models(
        eq, float(liftoff_speed),
        mean_accel=DEFAULT.mean_accel if mean_accel is None else float(mean_accel), dt=dt,
        profiles=tuple(profiles), maneuvers=tuple(maneuvers),
        models=varying.SPEED_MODELS if models is None else tuple(models))


# --- guideway irregularity: the pod's response to the track ------------------------------

def _track_setup(design: Any, view: str, speed: float | None, cushions: str,
                 passengers: Points | None, allow_unstable: bool
                 ) -> tuple[Any, dict[str, Any], Points | None]:
    """The linear model at ``speed`` (the design re-solved there when a speed is given), its
    footprints and passenger points, with the stability check."""
    import math

    from podsim.analysis.passengers import cabin_points
    from podsim.analysis.stability import require
    from podsim.analysis.track import footprints

    if _is_model(design):
        from podsim.models.linear import LinearModel

        if not isinstance(design, LinearModel):
            raise TypeError("the track response needs a linear model, not a NonlinearModel")
        require(design, allow_unstable)
        return design, {}, passengers
    if isinstance(design, Equilibrium):
        eq = design
        if speed is not None and speed != eq.design.operating.speed:
            eq = solve_equilibrium(eq.design.replace({"operating.speed": float(speed)}))
    else:
        base = explicit(design)[0]
        if speed is not None:
            if not (isinstance(speed, int | float) and math.isfinite(speed) and speed > 0):
                raise ArgumentError(Problem("speed", speed, "must be a finite speed > 0 m/s"))
            base = base.replace({"operating.speed": float(speed)})
        eq = solve_equilibrium(base)
    model = linear_model(eq, view, cushions=cushions)
    require(model, allow_unstable)
    return model, footprints(eq.design), \
        (cabin_points(eq.design) if passengers is None else passengers)


def track_response(design: Any, track: str | os.PathLike[str] | RationalSpectrum | TrackProfile,
                   *, view: str = "7dof", speed: float | None = None, duration: float = 15.0,
                   dt: float | None = None, seed: int = 0,
                   wavelengths: tuple[float, float] = (1.0, 100.0),
                   cushions: str = "dynamic", passengers: Points | None = None,
                   allow_unstable: bool = False) -> xarray.Dataset:
    """The response at constant speed to a rough guideway (:mod:`podsim.analysis.track`).

    Parameters
    ----------
    design : str, path, Intent, Design, Equilibrium or LinearModel
        A model is used as it is (no footprints, no default passenger points).
    track : str, path, RationalSpectrum or TrackProfile
        A spectrum name (``"german-low"``, ``"fra-5"``, ...; :data:`podsim.guideway.SPECTRA`)
        or a spectrum, realised with ``seed`` over ``wavelengths``; a measured profile's CSV
        file (:func:`podsim.guideway.read_profile`); or a profile.
    view : {"3dof", "4dof", "7dof"}
    speed : float, optional
        Travel speed [m/s]; default the design's (a design is re-solved at another speed).
    duration : float
        Simulated time [s], from rest at equilibrium (the start holds a transient).
    dt : float, optional
        Output and sampling step [s]; default 1 ms, and for a realised spectrum at most an
        eighth of the shortest wavelength's period lambda_min / v (the hold on the sampled
        elevations then errs by < (pi / 8)^2 / 6 = 2.6 % at the top of the band, far less
        below it).
    seed : int
        Seed of the realisation.
    wavelengths : (float, float)
        Band of the realisation (lambda_min, lambda_max) [m].
    cushions : {"dynamic", "quasi-static"}
    passengers : mapping of str to (x, y, z), optional
        Default the cabin's front, middle and rear points.
    allow_unstable : bool
        Run an unstable operating point anyway.

    Returns
    -------
    xarray.Dataset
        As a maneuver run (gaps, element forces, accelerations, passenger points), plus the
        track elevation and rate each gap element sees.

    Raises
    ------
    TypeError
        When ``design`` or ``track`` is of the wrong kind.
    ArgumentError
        For a bad speed, duration, step, seed, band or profile file.
    UnstableError
        For an unstable operating point without ``allow_unstable``.

    Examples
    --------
    >>> import podsim
    >>> run = podsim.track_response("industrial-pod-v1", "german-low", duration=0.2)
    >>> run.sizes["gap_element"]
    24
    """
    from podsim.analysis import track as _track
    from podsim.guideway import RationalSpectrum, TrackProfile, read_profile, spectrum

    model, fps, points = _track_setup(design, view, speed, cushions, passengers, allow_unstable)
    v = float(model.operating_point["speed_m_s"]) if speed is None else float(speed)
    if isinstance(track, str) and not track.lower().endswith(".csv"):
        track = spectrum(track)
    elif isinstance(track, str | os.PathLike):
        track = read_profile(track)
    if not isinstance(track, RationalSpectrum | TrackProfile):
        raise TypeError(f"track must be a spectrum name, a spectrum, a CSV path or a "
                        f"TrackProfile, not {type(track).__name__}")
    return _track.ride(model, track, duration, speed=v, seed=seed, wavelengths=wavelengths,
                       dt=dt, footprints=fps, points=points)


def frequency_response(design: Any, frequencies: Any = None, *, view: str = "7dof",
                       speed: float | None = None, cushions: str = "dynamic",
                       passengers: Points | None = None,
                       allow_unstable: bool = False) -> FrequencyResponse:
    """Transmissibility from the guideway and from the maneuver load to the gaps and the
    passenger points (:func:`podsim.analysis.track.frequency_response`).

    Parameters
    ----------
    design : str, path, Intent, Design, Equilibrium or LinearModel
    frequencies : array_like, optional
        [Hz]; default 400 log-spaced from 0.1 to 200 Hz.
    view, speed, cushions, passengers, allow_unstable
        As :func:`track_response`.

    Returns
    -------
    FrequencyResponse
        Complex H per unit track elevation [m] and per unit maneuver acceleration [m/s^2].

    Raises
    ------
    TypeError
        When ``design`` is of the wrong kind.
    ArgumentError
        For bad frequencies or speed.
    UnstableError
        For an unstable operating point without ``allow_unstable``.

    Examples
    --------
    >>> import podsim
    >>> h = podsim.frequency_response("industrial-pod-v1", [1.0, 10.0])
    >>> h.track.shape[0]
    2
    """
    import numpy as np

    from podsim.analysis import track as _track

    model, fps, points = _track_setup(design, view, speed, cushions, passengers, allow_unstable)
    f = np.geomspace(0.1, 200.0, 400) if frequencies is None else frequencies
    return _track.frequency_response(model, f, speed=speed, footprints=fps, points=points)


def track_statistics(design: Any, spectrum: str | RationalSpectrum, *, view: str = "7dof",
                     speed: float | None = None,
                     wavelengths: tuple[float, float] = (1.0, 100.0),
                     cushions: str = "dynamic", passengers: Points | None = None,
                     allow_unstable: bool = False) -> Stationary:
    """Stationary output PSDs |H|^2 S_t and their rms for a guideway spectrum at constant
    speed (:func:`podsim.analysis.track.stationary`).

    Parameters
    ----------
    design : str, path, Intent, Design, Equilibrium or LinearModel
    spectrum : str or RationalSpectrum
        A name of :data:`podsim.guideway.SPECTRA` or a spectrum.
    wavelengths : (float, float)
        The band (lambda_min, lambda_max) [m] of the integral.
    view, speed, cushions, passengers, allow_unstable
        As :func:`track_response`.

    Returns
    -------
    Stationary
        ``rms`` per output (gaps [m], passenger accelerations [m/s^2]) and the PSDs.

    Raises
    ------
    TypeError
        When ``design`` is of the wrong kind.
    ArgumentError
        For an unknown spectrum, bad band or speed.
    UnstableError
        For an unstable operating point without ``allow_unstable``.

    Examples
    --------
    >>> import podsim
    >>> st = podsim.track_statistics("industrial-pod-v1", "german-low")
    >>> st.rms["gap c01"] > 0
    True
    """
    from podsim.analysis import track as _track
    from podsim.guideway import spectrum as _spectrum

    model, fps, points = _track_setup(design, view, speed, cushions, passengers, allow_unstable)
    spec = _spectrum(spectrum) if isinstance(spectrum, str) else spectrum
    return _track.stationary(model, spec, wavelengths=wavelengths, speed=speed,
                             footprints=fps, points=points)


# ---- stability across the speed range ------------------------------------------------------


def stability(design: DesignLike, *, views: Sequence[str] | None = None,
              variants: Sequence[str] | None = None, points: int | None = None,
              eds: str = "circuit", speed_rtol: float | None = None) -> SpeedStability:
    """Stability from lift-off to 1.2 x cruise: every mode's frequency and damping ratio
    against speed with the cushions' pressure states and the EDS circuit states, the
    critical speeds, for the design and its EDS-only variant
    (:mod:`podsim.analysis.speed_stability`).

    Parameters
    ----------
    design : str, path, Intent or Design
    views : sequence of str, optional
        Any of "3dof", "4dof", "7dof" (default all).
    variants : sequence of str, optional
        Any of "hybrid" (the design), "eds-only" (carried by its arrays alone); default both.
    points : int, optional
        Speeds of the sweep (default 24), geometrically spaced from lift-off.
    eds : {"circuit", "quasi-static"}
        How the arrays enter the models.
    speed_rtol : float, optional
        Bisection tolerance on a critical speed, relative (default 1e-3).

    Returns
    -------
    SpeedStability

    Raises
    ------
    TypeError
        When ``design`` is none of the accepted kinds.
    DesignError
        When the file is invalid or the intent cannot be sized.
    ArgumentError
        For a view, variant, point count, EDS option or tolerance out of range.

    Examples
    --------
    >>> import podsim
    >>> found = podsim.stability("industrial-pod-v1", views=["4dof"], variants=["hybrid"],
    ...                          points=4)
    >>> found.variants[0].views[0].view
    '4dof'
    """
    from podsim.analysis import speed_stability as ss

    return ss.speed_stability(
        explicit(design)[0], ss.VIEWS if views is None else tuple(views),
        ss.VARIANTS if variants is None else tuple(variants),
        ss.POINTS if points is None else points, eds,
        ss.SPEED_RTOL if speed_rtol is None else speed_rtol)
