"""Flexible track, first slice: the vertical Timoshenko rail on discrete fasteners over a rigid
base, as a structure component of the engine (equations and references in docs/track.md).

    from raildyn import ModelBuilder, track
    b = ModelBuilder()
    rail = track.add_rail(b, "rail", track.rail_section("UIC60"), spans=40, spacing=0.65)
    track.add_fasteners(b, rail, track.FastenerParameters(stiffness=60e6, damping=50e3))
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources

import numpy as np
import scipy.sparse as sp
import yaml

from raildyn.errors import ModelError
from raildyn.model import BeamLineSpec, ModelBuilder, StructureNodeSpec


@dataclass(frozen=True)
class RailSection:
    """Section data of a rail [SI]."""

    name: str
    area: float
    second_moment_y: float
    second_moment_z: float
    youngs_modulus: float
    shear_modulus: float
    density: float
    shear_coefficient: float
    source: str = ""

    @property
    def mass_per_length(self) -> float:
        return self.density * self.area

    @property
    def bending_stiffness(self) -> float:
        return self.youngs_modulus * self.second_moment_y

    @property
    def shear_stiffness(self) -> float:
        return self.shear_coefficient * self.shear_modulus * self.area


def rail_section(name: str) -> RailSection:
    """A built-in rail section (``UIC60``, ``CHN60``) from ``library/rails.yaml``."""
    data = yaml.safe_load(resources.files("raildyn.library").joinpath("rails.yaml").read_text())
    if name not in data:
        raise ModelError(f"rail section {name!r} is unknown: expected one of {sorted(data)}")
    entry = dict(data[name])
    source = str(entry.pop("source", ""))
    fields = {f for f in RailSection.__dataclass_fields__ if f not in ("name", "source")}
    if set(entry) != fields:
        raise ModelError(f"rail section {name!r}: fields {sorted(entry)} in rails.yaml: expected {sorted(fields)}")
    values = {}
    for key, value in entry.items():
        try:
            values[key] = float(value)  # YAML 1.1 reads 7.69e-3 as a number but 769e-5 as text
        except (TypeError, ValueError):
            raise ModelError(f"rail section {name!r}: field {key!r} = {value!r} is invalid: expected a number") from None
        if not (np.isfinite(values[key]) and values[key] > 0):
            raise ModelError(f"rail section {name!r}: field {key!r} = {value!r} is invalid: expected a value > 0")
    return RailSection(name=name, source=source, **values)


@dataclass(frozen=True)
class FastenerParameters:
    """Vertical rail pad and fastener stiffness [N/m] and damping [N s/m] per support."""

    stiffness: float = 60e6
    damping: float = 50e3


def timoshenko_element(section: RailSection, length: float) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness (4x4, on w1, psi1, w2, psi2) of the exact two-node Timoshenko element
    (interdependent interpolation, locking-free), and the lumped nodal masses (w, psi) of one node's
    half element: rho A l / 2 and rho I l / 2."""
    ei, ks, l = section.bending_stiffness, section.shear_stiffness, float(length)
    phi = 12.0 * ei / (ks * l * l)
    k = ei / ((1 + phi) * l**3) * np.array([
        [12, 6 * l, -12, 6 * l],
        [6 * l, (4 + phi) * l * l, -6 * l, (2 - phi) * l * l],
        [-12, -6 * l, 12, -6 * l],
        [6 * l, (2 - phi) * l * l, -6 * l, (4 + phi) * l * l],
    ])
    half = np.array([section.mass_per_length * l / 2, section.density * section.second_moment_y * l / 2])
    return k, half


@dataclass(frozen=True)
class Rail:
    """A rail built by :func:`add_rail`: its structure name, node positions and support nodes."""

    name: str
    section: RailSection
    x: np.ndarray            #: node positions along the track [m]
    support_nodes: tuple[int, ...]
    spacing: float
    elements_per_span: int

    def node(self, i: int) -> str:
        return f"n{i}"

    def nearest_node(self, x: float) -> int:
        return int(np.argmin(np.abs(self.x - x)))


def add_rail(builder: ModelBuilder, name: str, section: RailSection, spans: int, spacing: float,
             elements_per_span: int = 8, x0: float | None = None, y: float = 0.0,
             damping_ratio_of_stiffness: float = 0.0) -> Rail:
    """Adds a vertical Timoshenko rail of `spans` fastener spacings (support at every
    `elements_per_span`-th node, the ends over supports) centred on x = 0 (or starting at `x0`).
    Coordinates ``w[i]`` (z, down) and ``psi[i]`` (section rotation, = dw/dx; the marker pitch is
    -psi); nodes ``n{i}``. `damping_ratio_of_stiffness` adds stiffness-proportional damping
    C = beta K (beta in s)."""
    if spans < 1 or elements_per_span < 1:
        raise ModelError(f"rail '{name}': fields 'spans' = {spans}, 'elements_per_span' = {elements_per_span}: "
                         "expected at least 1 each")
    if not (np.isfinite(spacing) and spacing > 0):
        raise ModelError(f"rail '{name}': field 'spacing' = {spacing!r} is invalid: expected a spacing > 0 m")
    n_el = spans * elements_per_span
    if n_el > 200_000:
        raise ModelError(f"rail '{name}': {n_el} elements is too many: expected at most 200000 "
                         "(use fewer spans; the travelling window keeps the length short)")
    l = spacing / elements_per_span
    start = -spans * spacing / 2 if x0 is None else float(x0)
    x = start + l * np.arange(n_el + 1)
    ke, half = timoshenko_element(section, l)
    nd = 2 * (n_el + 1)
    rows, cols, vals = [], [], []
    for e in range(n_el):
        idx = np.array([2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3])
        rows.append(np.repeat(idx, 4))
        cols.append(np.tile(idx, 4))
        vals.append(ke.ravel())
    stiffness = sp.csc_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(nd, nd))
    mass = np.zeros(nd)
    mass[0::2] = 2 * half[0]
    mass[1::2] = 2 * half[1]
    mass[[0, 1]] = half
    mass[[-2, -1]] = half
    names = [f"{kind}[{i}]" for i in range(n_el + 1) for kind in ("w", "psi")]
    nodes = [StructureNodeSpec(f"n{i}", (float(x[i]), y, 0.0), coordinates=(-1, -1, 2 * i, -1, 2 * i + 1, -1),
                               signs=(1, 1, 1, 1, -1, 1)) for i in range(n_el + 1)]
    phi = 12.0 * section.bending_stiffness / (section.shear_stiffness * l * l)
    builder.add_structure(name, names, mass, stiffness, damping_ratio_of_stiffness * stiffness, nodes,
                          line=BeamLineSpec(x, np.full(n_el, phi)))
    return Rail(name, section, x, tuple(range(0, n_el + 1, elements_per_span)), spacing, elements_per_span)


def add_fasteners(builder: ModelBuilder, rail: Rail, fastener: FastenerParameters) -> list[str]:
    """Discrete vertical fasteners from every support node of `rail` to a rigid base; element
    names ``{rail}_fastener{k}`` (output fz = force on the base, positive downward)."""
    names = []
    for k, i in enumerate(rail.support_nodes):
        base = builder.add_ground_marker(f"{rail.name}_base{k}", (float(rail.x[i]), 0.0, 0.0))
        node = builder.add_structure_node_marker(f"{rail.name}_support{k}", rail.name, rail.node(i))
        names.append(builder.add_spring_damper(f"{rail.name}_fastener{k}", base, node,
                                               stiffness=(0.0, 0.0, fastener.stiffness),
                                               damping=(0.0, 0.0, fastener.damping)))
    return names


def beam_on_elastic_foundation(section: RailSection, foundation_modulus: float, load: float, x: np.ndarray):
    """Closed form (Hetenyi 1946) for an Euler-Bernoulli beam on a continuous Winkler foundation
    of modulus k [N/m^2] under a point load P at x = 0: deflection and bending moment."""
    beta = (foundation_modulus / (4 * section.bending_stiffness)) ** 0.25
    ax = beta * np.abs(x)
    w = load * beta / (2 * foundation_modulus) * np.exp(-ax) * (np.cos(ax) + np.sin(ax))
    m = load / (4 * beta) * np.exp(-ax) * (np.cos(ax) - np.sin(ax))
    return w, m


def pinned_pinned_frequency(section: RailSection, span: float) -> float:
    """Lower root of the Timoshenko dispersion relation at wavenumber pi / span [Hz]."""
    k = np.pi / span
    ra, ri = section.mass_per_length, section.density * section.second_moment_y
    ks, ei = section.shear_stiffness, section.bending_stiffness
    roots = np.roots([ra * ri, -(ra * (ei * k * k + ks) + ri * ks * k * k), ks * k * k * (ei * k * k + ks) - (ks * k) ** 2])
    return float(np.sqrt(np.min(roots.real)) / (2 * np.pi))


def timoshenko_foundation_deflection(section: RailSection, foundation_modulus: float, load: float) -> float:
    """Deflection under a point load P of a Timoshenko beam on a continuous Winkler foundation,
    from the exact Fourier integral of EI w'''' - (EI k / kGA) w'' + k w = P delta - (EI / kGA) P delta'':
    w(0) = (P / pi) int_0^inf (1 + EI s^2 / kGA) / (EI s^4 + EI k s^2 / kGA + k) ds."""
    from scipy.integrate import quad

    ei, ks, k = section.bending_stiffness, section.shear_stiffness, foundation_modulus
    value, _ = quad(lambda s: (1 + ei * s * s / ks) / (ei * s**4 + ei * k * s * s / ks + k), 0.0, np.inf, limit=200)
    return load / np.pi * value


def element_end_moment(section: RailSection, length: float, q_element: np.ndarray) -> float:
    """Sagging bending moment M = -EI psi' at the right end of an element with nodal values
    (w1, psi1, w2, psi2); psi' from the interdependent interpolation (exact for no load inside)."""
    l = float(length)
    phi = 12.0 * section.bending_stiffness / (section.shear_stiffness * l * l)
    dpsi = np.array([6 / ((1 + phi) * l * l), (2 - phi) / ((1 + phi) * l), -6 / ((1 + phi) * l * l),
                     (4 + phi) / ((1 + phi) * l)])
    return float(-section.bending_stiffness * dpsi @ np.asarray(q_element, dtype=float))


@dataclass(frozen=True)
class BallastedSupport:
    """Zhai's ballasted-track support, per rail and sleeper: rail pad, half sleeper, ballast block
    and subgrade, each spring-damper in series (vertical). Defaults: Zhai (2004) as given in the
    project's reference README [SRC]; the shear coupling between neighbouring ballast blocks of
    Zhai's model is not included in this slice."""

    pad_stiffness: float = 65e6       # N/m
    pad_damping: float = 75e3         # N s/m
    sleeper_mass: float = 125.5       # kg, half sleeper
    ballast_mass: float = 531.4       # kg
    ballast_stiffness: float = 137.75e6
    ballast_damping: float = 58.8e3
    subgrade_stiffness: float = 77.5e6
    subgrade_damping: float = 31.15e3

    @property
    def series_stiffness(self) -> float:
        """Static stiffness of one support: pad, ballast and subgrade in series [N/m]."""
        return 1.0 / (1.0 / self.pad_stiffness + 1.0 / self.ballast_stiffness + 1.0 / self.subgrade_stiffness)


def add_ballasted_supports(builder: ModelBuilder, rail: Rail, support: BallastedSupport) -> dict[str, list[str]]:
    """At every support node of `rail`: a half sleeper (body ``{rail}_sleeper{k}``, dof z) on the
    pad, a ballast block (``{rail}_ballast{k}``) under it and the subgrade to the ground. Returns
    the element names per layer (``pad``, ``ballast``, ``subgrade``): ``{rail}_{layer}_spring{k}``,
    whose output fz is the load the layer passes down (compression positive)."""
    for field_name in BallastedSupport.__dataclass_fields__:
        value = getattr(support, field_name)
        if not (np.isfinite(value) and value >= 0) or (field_name.endswith(("mass", "stiffness")) and value <= 0):
            raise ModelError(f"ballasted support: field '{field_name}' = {value!r} is invalid: expected a value > 0")
    layers: dict[str, list[str]] = {"pad": [], "ballast": [], "subgrade": []}
    for k, i in enumerate(rail.support_nodes):
        x = float(rail.x[i])
        sleeper, ballast = f"{rail.name}_sleeper{k}", f"{rail.name}_ballast{k}"
        builder.add_rigid_body(sleeper, mass=support.sleeper_mass, dofs=["z"], position=(x, 0.0, 0.2))
        builder.add_rigid_body(ballast, mass=support.ballast_mass, dofs=["z"], position=(x, 0.0, 0.5))
        node = builder.add_structure_node_marker(f"{rail.name}_support{k}", rail.name, rail.node(i))
        top = builder.add_marker(f"{sleeper}_top", sleeper)
        bottom = builder.add_marker(f"{ballast}_cg", ballast)
        base = builder.add_ground_marker(f"{rail.name}_subgrade{k}", (x, 0.0, 0.8))
        for layer, (m_i, m_j, k_z, c_z) in {
            # marker i is the lower side: output fz is the load passed down, compression positive
            "pad": (top, node, support.pad_stiffness, support.pad_damping),
            "ballast": (bottom, top, support.ballast_stiffness, support.ballast_damping),
            "subgrade": (base, bottom, support.subgrade_stiffness, support.subgrade_damping),
        }.items():
            layers[layer].append(builder.add_spring_damper(f"{rail.name}_{layer}_spring{k}", m_i, m_j,
                                                           stiffness=(0.0, 0.0, k_z), damping=(0.0, 0.0, c_z)))
    return layers


@dataclass(frozen=True)
class TravellingWindow:
    """The travelling track window (see docs/track.md): at a shift every track coordinate takes the
    value of the coordinate one support period ahead (`from_index`), and the trigger marker falls
    back by one period; a shift is due when the trigger marker passes `trigger_x` in the window."""

    period: float
    from_index: np.ndarray
    trigger_marker: int
    trigger_x: float

    def to_core(self):
        from raildyn import _core

        w = _core.TrackWindow()
        w.period = float(self.period)
        w.from_ = [int(i) for i in self.from_index]
        w.trigger_marker = int(self.trigger_marker)
        w.trigger_x = float(self.trigger_x)
        return w


def travelling_window(model, rail: Rail, trigger_marker: str, trigger_x: float | None = None) -> TravellingWindow:
    """The window for `rail` and its supports (fastener bases, sleepers and ballast blocks named as
    :func:`add_fasteners` and :func:`add_ballasted_supports` name them): rail coordinates shift by
    one span (`elements_per_span` nodes), support bodies by one support. `trigger_x` defaults to one
    period ahead of the rail's centre, so the loads stay in the middle span."""
    import re

    names = model.coordinate_names
    index = {name: i for i, name in enumerate(names)}
    from_index = np.arange(len(names))
    eps = rail.elements_per_span
    rail_coordinate = re.compile(rf"^{re.escape(rail.name)}\.(w|psi)\[(\d+)\]$")
    support_body = re.compile(rf"^{re.escape(rail.name)}_(sleeper|ballast)(\d+)\.(.+)$")
    for i, name in enumerate(names):
        if m := rail_coordinate.match(name):
            ahead = f"{rail.name}.{m.group(1)}[{int(m.group(2)) + eps}]"
        elif m := support_body.match(name):
            ahead = f"{rail.name}_{m.group(1)}{int(m.group(2)) + 1}.{m.group(3)}"
        else:
            continue
        from_index[i] = index.get(ahead, i)  # the front period keeps its values
    marker = model.marker_names.index(trigger_marker) if trigger_marker in model.marker_names else -1
    if marker < 0:
        raise ModelError(f"travelling window: field 'trigger_marker' = {trigger_marker!r} is unknown: expected a moving marker")
    centre = 0.5 * (rail.x[0] + rail.x[-1])
    return TravellingWindow(rail.spacing, from_index, marker, centre + rail.spacing if trigger_x is None else trigger_x)


def receptance(model, rail: Rail, load_x: float, response_x, frequencies) -> np.ndarray:
    """Point (response at the load) or transfer receptance of a track model [m/N], complex, one
    row per frequency and one column per response position: the vertical displacement of the rail
    at `response_x` per unit harmonic vertical force at `load_x` (both snapped to the nearest rail
    node), from the linearised model (sparse solve per frequency)."""
    from raildyn import analysis

    response = np.atleast_1d(np.asarray(response_x, dtype=float))
    lin = analysis.linearize(model)
    force = np.zeros(model.num_coordinates)
    force[model.coordinate_index(f"{rail.name}.w[{rail.nearest_node(load_x)}]")] = 1.0
    columns = [model.coordinate_index(f"{rail.name}.w[{rail.nearest_node(x)}]") for x in response]
    return analysis.frequency_response(lin, np.asarray(frequencies, dtype=float), force)[:, columns]
