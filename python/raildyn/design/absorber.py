"""The equipment as a dynamic vibration absorber of a carbody mode (seed 000 §4.3, seed 002 §3,
seed 003 §4.3; docs/design.md "Absorber tuning").

The carbody mode is the main system (equivalent mass m_1 at the mounts, natural frequency
f_a), the equipment on its mounts the absorber (m_2, k_2, c_2). With mu = m_2 / m_1,
gamma = f_d / f_a (f_d = sqrt(k_2 / m_2) / 2 pi, k_2 the mounts' total dynamic stiffness in the
direction), lambda = f / f_a and Den Hartog's damping ratio zeta = c_2 / (2 m_2 w_a), the main
mass under F_0 e^{i w t} (seed 002 eqs. 1-4) responds with

    X_1 / delta_st = sqrt(((gamma^2 - lambda^2)^2 + (2 zeta lambda)^2) /
                          (((1 - lambda^2)(gamma^2 - lambda^2) - mu gamma^2 lambda^2)^2
                           + (2 zeta lambda)^2 (1 - (1 + mu) lambda^2)^2)),   delta_st = F_0 / k_1,

and its acceleration is lambda^2 times that (seed 002 eq. 5, A_1 / (delta_st w_a^2); seed 002
writes the absorber's own xi = c_2 / (2 sqrt(m_2 k_2)) = zeta / gamma). Every zeta's curve passes
through two fixed points P, Q (raildyn.references.absorber_fixed_points). Making their heights equal
is the fixed-point optimum; which response is equalised names the criterion:

- ``den_hartog``: the main mass's **displacement** (Den Hartog, Mechanical Vibrations, 1934/1956:
  force-excited undamped primary): gamma = 1 / (1 + mu), with the optimum damping
  zeta = sqrt(3 mu / (8 (1 + mu)^3)) (seed 003 eq. 10 quotes both).
- ``acceleration``: the main mass's **acceleration** A_1 / F_0, the response seed 002 eq. 4-5
  writes: equal heights lambda_P^2 / (1 - (1 + mu) lambda_P^2) = lambda_Q^2 / ((1 + mu) lambda_Q^2 - 1)
  with lambda_P^2 lambda_Q^2 = 2 gamma^2 / (2 + mu) and lambda_P^2 + lambda_Q^2 = 2 (1 + (1 + mu)
  gamma^2) / (2 + mu) give gamma = 1 / sqrt(1 + mu), the ratio seeds 002 (eq. 7), 000 (eq. 19) and
  003 (eq. 13) use. Its optimum damping has no closed form here: the zeta that minimises the
  larger peak (found numerically, H-infinity for that gamma).

The equivalent mass of a mass-normalised mode at a point with shape value phi is m_eq = 1 / phi^2
(the modal equation q'' + w^2 q = phi F becomes m_eq x'' + m_eq w^2 x = F for x = phi q). An
equipment on several mounts i of stiffness k_i moving as one body couples to the mode through
sum k_i phi_i: equivalent_mass uses the stiffness-weighted mean phi_bar = sum k_i phi_i / sum k_i,
exact when the phi_i are equal (a symmetric layout in a symmetric mode); the spread
sum k_i (phi_i - phi_bar)^2 only stiffens the mode and is reported.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize_scalar

from raildyn.errors import ModelError
from raildyn.modal import ModalData
from raildyn.references import absorber_fixed_points, absorber_response, fixed_point_height

CRITERIA = ("den_hartog", "acceleration")
_DIRECTIONS = {"x": 0, "y": 1, "z": 2}


def _positive(value, field: str, where: str, unit: str) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        v = float("nan")
    if not (np.isfinite(v) and v > 0):
        raise ModelError(f"{where}: field '{field}' = {value!r} is invalid: expected a finite value > 0 {unit}")
    return v


def _criterion(criterion: str, where: str) -> str:
    if criterion not in CRITERIA:
        raise ModelError(f"{where}: field 'criterion' = {criterion!r} is invalid: expected one of {list(CRITERIA)}")
    return criterion


def optimum_frequency_ratio(mu: float, criterion: str = "den_hartog") -> float:
    """gamma_opt = f_d / f_a: 1 / (1 + mu) (``den_hartog``, displacement) or 1 / sqrt(1 + mu)
    (``acceleration``, the seeds' ratio)."""
    mu = _positive(mu, "mu", "absorber tuning", "(mass ratio)")
    if _criterion(criterion, "absorber tuning") == "den_hartog":
        return float(1.0 / (1.0 + mu))
    return float(1.0 / np.sqrt(1.0 + mu))


def den_hartog_damping(mu: float) -> float:
    """Den Hartog's optimum damping ratio zeta = c_2 / (2 m_2 w_a) = sqrt(3 mu / (8 (1 + mu)^3))."""
    mu = _positive(mu, "mu", "absorber tuning", "(mass ratio)")
    return float(np.sqrt(3 * mu / (8 * (1 + mu) ** 3)))


def primary_response(lam, mu: float, gamma: float, zeta: float, quantity: str = "acceleration") -> np.ndarray:
    """The main mass's response against lambda = f / f_a (seed 002 eqs. 4-5): ``acceleration``
    A_1 / (delta_st w_a^2) or ``displacement`` X_1 / delta_st, with Den Hartog's zeta = c_2 /
    (2 m_2 w_a). Computed by raildyn.references.absorber_response (seed 002 eq. 5)."""
    if quantity not in ("acceleration", "displacement"):
        raise ModelError(f"absorber response: field 'quantity' = {quantity!r} is invalid: expected 'acceleration' "
                         "or 'displacement'")
    lam = np.asarray(lam, dtype=float)
    gamma = _positive(gamma, "gamma", "absorber response", "(frequency ratio)")
    acc = absorber_response(lam, mu, gamma, float(zeta) / gamma)
    return acc if quantity == "acceleration" else acc / lam**2


def fixed_point_heights(mu: float, gamma: float, quantity: str = "acceleration") -> tuple[float, float]:
    """The response at P and Q, from the zeta -> infinity limit (the main and absorber masses
    move together): displacement 1 / |1 - (1 + mu) lambda^2|, acceleration lambda^2 times that."""
    lp, lq = absorber_fixed_points(mu, gamma)
    power = 0.0 if quantity == "acceleration" else -2.0
    return tuple(float(fixed_point_height(mu, lam) * lam**power) for lam in (lp, lq))


def peak_response(mu: float, gamma: float, zeta: float, quantity: str = "acceleration",
                  lam: np.ndarray | None = None) -> float:
    """The largest response over lambda (0.3 to 2, 8001 points unless `lam` is given)."""
    lam = np.linspace(0.3, 2.0, 8001) if lam is None else lam
    return float(primary_response(lam, mu, gamma, zeta, quantity).max())


def minimax_damping(mu: float, gamma: float, quantity: str = "acceleration") -> float:
    """The zeta (Den Hartog's definition) that minimises the larger peak of `quantity` at this
    gamma, found numerically (bounded scalar search on a response sampled every 2e-4 in lambda)."""
    lam = np.linspace(0.3, 2.0, 8501)
    res = minimize_scalar(lambda z: peak_response(mu, gamma, z, quantity, lam), bounds=(1e-3, 1.0), method="bounded",
                          options={"xatol": 1e-6})
    return float(res.x)


@dataclass(frozen=True)
class AbsorberTuning:
    """The tuned absorber: criterion; mass ratio mu; main (equivalent) and absorber masses [kg];
    main frequency f_a and tuned frequency f_d [Hz]; gamma = f_d / f_a; the absorber's total
    dynamic stiffness k_2 = m_2 (2 pi f_d)^2 [N/m] (divide by the number of mounts for one mount;
    by the dynamic-to-static ratio for the static stiffness); the optimum damping as Den Hartog's
    zeta = c_2 / (2 m_2 w_a), as the absorber's own xi = c_2 / (2 sqrt(m_2 k_2)) = zeta / gamma and as
    c_2 [N s/m]; the fixed points lambda_P, lambda_Q and their heights (acceleration)."""

    criterion: str
    mu: float
    main_mass: float
    absorber_mass: float
    main_frequency: float
    gamma: float
    frequency: float
    stiffness: float
    zeta: float
    xi: float
    damping: float
    fixed_points: tuple[float, float]
    fixed_point_heights: tuple[float, float]


def tune_absorber(absorber_mass: float, main_mass: float, main_frequency: float,
                  criterion: str = "den_hartog") -> AbsorberTuning:
    """Tune an absorber of `absorber_mass` [kg] to a mode of equivalent `main_mass` [kg] at
    `main_frequency` [Hz] by `criterion` (``den_hartog`` or ``acceleration``, above)."""
    where = "absorber tuning"
    m2 = _positive(absorber_mass, "absorber_mass", where, "kg")
    m1 = _positive(main_mass, "main_mass", where, "kg")
    fa = _positive(main_frequency, "main_frequency", where, "Hz")
    criterion = _criterion(criterion, where)
    mu = m2 / m1
    gamma = optimum_frequency_ratio(mu, criterion)
    zeta = den_hartog_damping(mu) if criterion == "den_hartog" else minimax_damping(mu, gamma, "acceleration")
    fd = gamma * fa
    k2 = m2 * (2 * np.pi * fd) ** 2
    return AbsorberTuning(criterion=criterion, mu=mu, main_mass=m1, absorber_mass=m2, main_frequency=fa, gamma=gamma,
                          frequency=float(fd), stiffness=float(k2), zeta=zeta, xi=float(zeta / gamma),
                          damping=float(2 * zeta * m2 * 2 * np.pi * fa), fixed_points=absorber_fixed_points(mu, gamma),
                          fixed_point_heights=fixed_point_heights(mu, gamma, "acceleration"))


@dataclass(frozen=True)
class EquivalentMass:
    """A mode's equivalent mass at a group of points: m_eq = 1 / phi_bar^2 [kg] with phi_bar the
    weighted mean of the shape values `phi` [1/sqrt(kg)] at `nodes`; `spread` = sum w (phi -
    phi_bar)^2 / (sum w phi_bar^2), the relative stiffening the 2-DOF model leaves out."""

    mode: str
    frequency: float
    direction: str
    nodes: tuple[str, ...]
    phi: np.ndarray
    weights: np.ndarray
    phi_mean: float
    mass: float
    spread: float


def equivalent_mass(modal: ModalData, mode: str | int, nodes: Sequence[str], direction: str = "z",
                    weights: Sequence[float] | None = None) -> EquivalentMass:
    """The equivalent mass of `mode` (name or index) of mass-normalised `modal` data at `nodes`
    (one point: 1 / phi^2; several mounts: weighted by `weights`, e.g. their stiffness in
    `direction`, equal by default)."""
    where = f"equivalent mass of '{modal.name}'"
    if direction not in _DIRECTIONS:
        raise ModelError(f"{where}: field 'direction' = {direction!r} is invalid: expected one of "
                         f"{list(_DIRECTIONS)}")
    if isinstance(mode, str):
        if mode not in modal.mode_names:
            raise ModelError(f"{where}: field 'mode' = {mode!r} is unknown: expected one of {list(modal.mode_names)}")
        index = modal.mode_names.index(mode)
    elif isinstance(mode, (int, np.integer)) and not isinstance(mode, bool) and 0 <= mode < modal.num_modes:
        index = int(mode)
    else:
        raise ModelError(f"{where}: field 'mode' = {mode!r} is invalid: expected a mode name or an index "
                         f"0..{modal.num_modes - 1}")
    nodes = tuple(nodes)
    if not nodes:
        raise ModelError(f"{where}: field 'nodes' = []: expected at least one interface node")
    phi = np.array([modal.shapes(n)[_DIRECTIONS[direction], index] for n in nodes])
    w = np.ones(len(nodes)) if weights is None else np.asarray(weights, dtype=float)
    if w.shape != phi.shape or not np.all(np.isfinite(w)) or np.any(w < 0) or w.sum() <= 0:
        raise ModelError(f"{where}: field 'weights' = {np.asarray(weights).tolist()} is invalid: expected "
                         f"{len(nodes)} finite weights >= 0, not all zero")
    mean = float(np.sum(w * phi) / w.sum())
    if abs(mean) < 1e-12 * max(1.0, float(np.abs(phi).max())) or mean == 0.0:
        raise ModelError(f"{where}: mode {modal.mode_names[index]!r} has a (weighted) shape value of {mean:.3g} "
                         f"at {list(nodes)} in {direction}: expected points that move in this mode")
    spread = float(np.sum(w * (phi - mean) ** 2) / (w.sum() * mean**2))
    return EquivalentMass(mode=modal.mode_names[index], frequency=float(modal.frequencies[index]), direction=direction,
                          nodes=nodes, phi=phi, weights=w, phi_mean=mean, mass=1.0 / mean**2, spread=spread)
