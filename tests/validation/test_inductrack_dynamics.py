"""Independent time-domain checks of the Inductrack dynamics (eds.md §2.7, MODEL.md §4).

1. The envelope equation is the circuit law: integrating the real RL circuit
   ``L di/dt + R i = -dPhi/dt`` directly (while the speed ramps and the gap moves) gives the same
   current as ``Im[I exp(j theta)]`` from :class:`EnvelopeCircuit`, and the cycle average of the
   instantaneous co-energy forces equals the envelope forces.
2. The envelope's steady state reproduces :func:`evaluate`'s lift and drag.
3. A slow prescribed heave ``y = y0 + a sin(Omega t)`` integrated through the envelope ODE: the
   lift's in-phase part identifies the stiffness ``2 k F`` and its quadrature part the damping
   ``c``, below and above the transition speed.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from podsim.forces.inductrack import (
    EnvelopeCircuit,
    HalbachArray,
    LadderTrack,
    dynamic_stiffness,
    evaluate,
    transition_speed,
)

# MagnePlane-like laminated track under a 0.6 m wavelength array (eds.md §4 T1):
# R/L = 1124 1/s, v_t = 107.3 m/s
ARRAY = HalbachArray(remanence=1.48, thickness=0.15, segments=4, wavelength=0.6, width=0.75)
TRACK = LadderTrack(pitch=0.0105, conductor_area=0.0005334 * 0.005, resistivity=1.713e-8)
CIRCUIT = TRACK.circuit(ARRAY)
LENGTH = 5.0
ENV = EnvelopeCircuit(ARRAY, CIRCUIT, LENGTH)
K = ARRAY.wavenumber
ALPHA = CIRCUIT.resistance / CIRCUIT.inductance
VT = transition_speed(ARRAY, CIRCUIT)


Signal = Callable[[float], float]


def _envelope_rhs(
    gap: Signal, gap_rate: Signal, speed: Signal
) -> Callable[[float, np.ndarray], list[float]]:
    """Real two-state right-hand side of the complex envelope ODE, through the public API."""

    def rhs(t: float, u: np.ndarray) -> list[float]:
        d = complex(ENV.derivative(t, complex(u[0], u[1]), gap(t), gap_rate(t), speed(t)))
        return [d.real, d.imag]

    return rhs


# ------------------------------------------------------------------------------------------
# 1. envelope vs the raw circuit
# ------------------------------------------------------------------------------------------
def test_envelope_reproduces_raw_circuit_while_accelerating() -> None:
    v0, accel = 50.0, 1000.0  # m/s, m/s^2: omega sweeps 524 -> 1047 rad/s in 50 ms
    y0, dy, fy = 0.02, 0.002, 40.0  # gap 20 mm +/- 2 mm at 40 Hz

    def gap(t: float) -> float:
        return y0 + dy * math.sin(2 * math.pi * fy * t)

    def gap_rate(t: float) -> float:
        return dy * 2 * math.pi * fy * math.cos(2 * math.pi * fy * t)

    def speed(t: float) -> float:
        return v0 + accel * t

    def theta(t: float) -> float:
        return K * (v0 * t + 0.5 * accel * t * t)

    phi0 = ARRAY.peak_field * ARRAY.width / K  # Phi_a at zero gap

    def circuit_rhs(t: float, u: np.ndarray) -> list[float]:
        # L di/dt + R i = -dPhi/dt, Phi = Phi_a(y) sin(theta): the circuit law itself
        pa = phi0 * math.exp(-K * gap(t))
        th = theta(t)
        dphi = pa * (-K * gap_rate(t) * math.sin(th) + K * speed(t) * math.cos(th))
        return [(-dphi - CIRCUIT.resistance * u[0]) / CIRCUIT.inductance]

    i_start = complex(ENV.steady_state(y0, v0))
    t_end = 0.05
    t_eval = np.linspace(0.0, t_end, 2001)
    tol = {"rtol": 1e-11, "atol": 1e-12 * abs(i_start)}
    env = solve_ivp(
        _envelope_rhs(gap, gap_rate, speed),
        (0.0, t_end),
        [i_start.real, i_start.imag],
        method="DOP853",
        t_eval=t_eval,
        **tol,
    )
    raw = solve_ivp(
        circuit_rhs, (0.0, t_end), [i_start.imag], method="DOP853", t_eval=t_eval, **tol
    )
    assert env.success and raw.success
    phase = np.array([theta(t) for t in t_eval])
    i_env = np.imag((env.y[0] + 1j * env.y[1]) * np.exp(1j * phase))
    # both are the same linear ODE integrated at rtol 1e-11 over ~300 steps; 1e-8 of the current
    # amplitude leaves two decades for the accumulated local errors (the raw circuit oscillates
    # at omega, the envelope does not, so their errors are independent)
    np.testing.assert_allclose(i_env, raw.y[0], rtol=0, atol=1e-8 * abs(i_start))
    # the gap and speed really changed the current (the check is not of a constant)
    assert np.ptp(np.abs(env.y[0] + 1j * env.y[1])) > 0.1 * abs(i_start)


def test_cycle_averaged_forces_equal_envelope_forces() -> None:
    """Eq. 18 from the instantaneous forces i dPhi/dy and i dPhi/dx of the raw circuit."""
    y0, v = 0.015, 60.0
    omega = K * v
    pa = float(ENV.flux_amplitude(y0))
    i_ss = complex(ENV.steady_state(y0, v))

    def circuit_rhs(t: float, u: np.ndarray) -> list[float]:
        return [
            (-pa * omega * math.cos(omega * t) - CIRCUIT.resistance * u[0]) / CIRCUIT.inductance
        ]

    m, cycles = 64, 5
    t_eval = np.arange(m * cycles) * (2 * math.pi / omega) / m
    raw = solve_ivp(
        circuit_rhs,
        (0.0, t_eval[-1]),
        [i_ss.imag],
        method="DOP853",
        t_eval=t_eval,
        rtol=1e-12,
        atol=1e-13 * abs(i_ss),
    )
    i = raw.y[0]
    phase = omega * t_eval
    # per circuit: Fy = i dPhi/dy = -k i Phi, Fx = i dPhi/dX = k i Phi_a cos(theta); the
    # rectangle rule over whole cycles is exact for these trigonometric polynomials
    fy_avg = np.mean(-K * i * pa * np.sin(phase))
    fx_avg = np.mean(K * i * pa * np.cos(phase))
    fy_env, fx_env = ENV.forces(i_ss, y0)
    n = ENV.circuits
    # starting on the steady state leaves no transient; ODE error ~1e-11 relative
    assert n * fy_avg == pytest.approx(float(fy_env), rel=1e-9)
    assert n * fx_avg == pytest.approx(float(fx_env), rel=1e-9)
    assert float(fx_env) < 0  # the longitudinal force opposes the motion


# ------------------------------------------------------------------------------------------
# 2. steady state
# ------------------------------------------------------------------------------------------
def test_envelope_steady_state_matches_evaluate() -> None:
    gap = np.array([[0.002], [0.01], [0.03], [0.08]])
    speed = VT * np.array([0.0, 1e-3, 0.2, 1.0, 5.0, 300.0])
    state = evaluate(ARRAY, CIRCUIT, LENGTH, gap, speed)
    fy, fx = ENV.forces(ENV.steady_state(gap, speed), gap)
    # two algebraic routes to the same closed form: a few roundings, 1e-12 relative
    np.testing.assert_allclose(fy, state.lift, rtol=1e-12, atol=0)
    np.testing.assert_allclose(-fx, state.drag, rtol=1e-12, atol=0)


# ------------------------------------------------------------------------------------------
# 3. stiffness and damping from a slow forced heave
# ------------------------------------------------------------------------------------------
def _neglected_terms(v: float, omega_heave: float, amplitude: float) -> tuple[float, float]:
    """A-priori relative size of what the in-phase/quadrature identification neglects.

    Partial fractions of eds.md eq. 19: with ``p = R/L + j k v``,
    ``H(s) = 1 - (R/L) Re[1/(s + p)]`` (for real coefficients), so ``H(s) = sum_n h_n s^n``
    with ``h_0 = 1 - (R/L) Re(1/p)`` and ``h_n = (-1)^(n+1) (R/L) Re(p^-(n+1))``.
    Then ``Re K(j W) = K_0 [1 - h_2 W^2 / (2 h_0)] + O(W^4)`` and
    ``Im K(j W) / W = c [1 - h_3 W^2 / h_1] + O(W^4)``. The finite amplitude adds
    ``(2 k a)^2 / 8`` (the cubic term of exp(-2 k eta) projected on the fundamental).
    """
    p = complex(ALPHA, K * v)
    h0 = 1 - ALPHA * (1 / p).real
    h1 = ALPHA * (p**-2).real
    h2 = -ALPHA * (p**-3).real
    h3 = ALPHA * (p**-4).real
    amp = (2 * K * amplitude) ** 2 / 8
    eps_k = abs(h2) * omega_heave**2 / (2 * h0) + amp
    eps_c = abs(h3) * omega_heave**2 / abs(h1) + amp
    return eps_k, eps_c


@pytest.mark.parametrize("speed_ratio", [0.5, 3.0])
def test_forced_heave_identifies_stiffness_and_damping(speed_ratio: float) -> None:
    v = speed_ratio * VT
    y0 = 0.02
    a = 1.0e-4  # 2 k a = 2.1e-3 << 1: amplitude error (2ka)^2/8 = 5.5e-7
    pole = abs(complex(ALPHA, K * v))
    omega_heave = 0.01 * pole  # << R/L and << omega: O(Omega^2) error ~ 1e-4 (Omega/|p|)^2

    def gap(t: float) -> float:
        return y0 + a * math.sin(omega_heave * t)

    def gap_rate(t: float) -> float:
        return a * omega_heave * math.cos(omega_heave * t)

    period = 2 * math.pi / omega_heave
    t_start = 40.0 / ALPHA  # transients decay as exp(-R t / L): exp(-40) ~ 4e-18
    m, periods = 64, 2
    t_eval = t_start + np.arange(m * periods) * period / m
    i0 = complex(ENV.steady_state(y0, v))
    sol = solve_ivp(
        _envelope_rhs(gap, gap_rate, lambda t: v),
        (0.0, t_eval[-1]),
        [i0.real, i0.imag],
        method="DOP853",
        t_eval=t_eval,
        rtol=1e-11,
        atol=1e-12 * abs(i0),
    )
    assert sol.success
    fy, _ = ENV.forces(sol.y[0] + 1j * sol.y[1], [gap(t) for t in t_eval])
    phase = omega_heave * t_eval
    # dF = -(k_m sin + c Omega cos) a: projection over whole periods (rectangle rule, exact for
    # the harmonics present; the mean and 2 Omega parts drop out)
    in_phase = 2 * np.mean(fy * np.sin(phase))
    quadrature = 2 * np.mean(fy * np.cos(phase))
    k_id = -in_phase / a
    c_id = -quadrature / (a * omega_heave)

    state = evaluate(ARRAY, CIRCUIT, LENGTH, y0, v)
    k_an, c_an = float(state.stiffness), float(state.damping)
    eps_k, eps_c = _neglected_terms(v, omega_heave, a)
    # tolerance: twice the a-priori neglected O(Omega^2) + O(a^2) terms, plus 1e-8 for the
    # integration (rtol 1e-11 over ~2e3 steps)
    assert k_id == pytest.approx(k_an, rel=2 * eps_k + 1e-8)
    assert c_id == pytest.approx(c_an, rel=2 * eps_c + 1e-8)
    assert eps_k < 1e-3 and eps_c < 1e-3  # Omega small enough for the check to be sharp
    assert (c_id > 0) == (speed_ratio < 1)  # positively damped below v_t, negatively above
    # the same run against the exact K(j Omega): only the amplitude and ODE errors remain
    k_exact = complex(dynamic_stiffness(ARRAY, CIRCUIT, LENGTH, y0, v, 1j * omega_heave))
    amp = (2 * K * a) ** 2 / 8
    assert k_id == pytest.approx(k_exact.real, rel=2 * amp + 1e-8)
    assert c_id == pytest.approx(k_exact.imag / omega_heave, rel=2 * amp + 1e-8)
