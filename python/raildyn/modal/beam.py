"""Generator (a): the carbody as a free-free beam (docs/carbody_modes.md, "Beam carbody"):
vertical and lateral bending (Timoshenko, or Euler-Bernoulli with infinite shear stiffness),
torsion and axial motion, with uniform or piecewise properties along the length, solved by
finite elements (modal/elements.py) and scipy's shift-invert Lanczos.

Geometry: the beam axis runs along x from -L/2 to +L/2 through the section's centre of mass;
an interface point (x, y, z) is measured from the axis at mid-length and follows the section at
x rigidly (u_P = u(x) + r(x) x (0, y, z)), with the rotations r(x) of the beam's interpolation.

Closed-form references (raildyn.references.free_free_beam_frequencies; uniform, shear rigid; Blevins,
Formulas for Natural Frequency and Mode Shape, 1979, Tables 8-1 and 8-19): bending f_n = (beta_n L)^2 / (2 pi L^2) sqrt(E I / (rho A)) with
cos(beta L) cosh(beta L) = 1 (beta L = 4.7300, 7.8532, 10.9956, ...); torsion f_n = n / (2 L)
sqrt(G J / (rho I_p)); axial f_n = n / (2 L) sqrt(E A / (rho A)).

    beam = modal.CarbodyBeam(length=24.5, segments=(modal.BeamSegment(24.5, section),))
    data = modal.beam_carbody(beam, {"floor_centre": (0, 0, 0.9)}, modes=10)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from raildyn.errors import ModelError
from raildyn.modal import fe
from raildyn.modal.data import InterfaceNode, ModalData
from raildyn.modal.elements import BeamSection, _bending_shapes, beam_element

#: families of beam unknowns by their rows (x, y, z, roll, pitch, yaw) and the mode names they give
FAMILIES = (("longitudinal", (0,)), ("lateral_bending", (1, 5)), ("vertical_bending", (2, 4)), ("torsion", (3,)))


@dataclass(frozen=True)
class BeamSegment:
    """A stretch of the beam of `length` [m] with uniform `section` properties."""

    length: float
    section: BeamSection


@dataclass(frozen=True)
class CarbodyBeam:
    """A free-free beam of `segments` laid end to end (total length L, centred on x = 0),
    meshed with elements no longer than `element_length` [m], each segment with its own."""

    segments: tuple[BeamSegment, ...]
    element_length: float = 0.25

    @property
    def length(self) -> float:
        return float(sum(s.length for s in self.segments))

    def __post_init__(self):
        segments = tuple(self.segments)
        if not segments or len(segments) > 1000:
            raise ModelError(f"carbody beam: field 'segments' has {len(segments)} segments: expected 1..1000")
        for i, s in enumerate(segments):
            if not isinstance(s, BeamSegment) or not isinstance(s.section, BeamSection):
                raise ModelError(f"carbody beam: field 'segments[{i}]' is {type(s).__name__}: expected a BeamSegment "
                                 "with a BeamSection")
            if not (np.isfinite(s.length) and s.length > 0):
                raise ModelError(f"carbody beam: field 'segments[{i}].length' = {s.length!r} is invalid: expected a "
                                 "length > 0 m")
        if not (np.isfinite(self.element_length) and 0 < self.element_length):
            raise ModelError(f"carbody beam: field 'element_length' = {self.element_length!r} is invalid: expected a "
                             "length > 0 m")
        object.__setattr__(self, "segments", segments)

    @classmethod
    def uniform(cls, length: float, section: BeamSection, element_length: float = 0.25) -> CarbodyBeam:
        return cls((BeamSegment(length, section),), element_length)


@dataclass(frozen=True)
class BeamMesh:
    """Node positions x [m] and the section of each element."""

    x: np.ndarray
    sections: tuple[BeamSection, ...]

    def element_at(self, x: float) -> int:
        return int(np.clip(np.searchsorted(self.x, x, side="right") - 1, 0, self.x.size - 2))


def mesh(beam: CarbodyBeam) -> BeamMesh:
    x = [-beam.length / 2]
    sections = []
    for s in beam.segments:
        count = max(1, math.ceil(s.length / beam.element_length - 1e-9))
        x += list(x[-1] + s.length * np.arange(1, count + 1) / count)
        sections += [s.section] * count
    if len(sections) > fe.MAX_FE_DOFS // 6:
        raise ModelError(f"carbody beam: {len(sections)} elements: expected at most {fe.MAX_FE_DOFS // 6} (raise "
                         "'element_length')")
    return BeamMesh(np.array(x), tuple(sections))


def assemble(beam_mesh: BeamMesh):
    """Sparse K and M of the beam on six unknowns per node."""
    assembler = fe.Assembler(6 * beam_mesh.x.size)
    cache: dict[tuple, tuple] = {}
    for e, section in enumerate(beam_mesh.sections):
        l = float(beam_mesh.x[e + 1] - beam_mesh.x[e])
        key = (round(l, 12), section)
        if key not in cache:
            cache[key] = beam_element(l, section)
        assembler.add(np.concatenate([fe.node_dofs(e), fe.node_dofs(e + 1)]), *cache[key])
    return assembler.matrices()


def interpolation(beam_mesh: BeamMesh, x: float) -> tuple[np.ndarray, np.ndarray]:
    """Rows (x, y, z, roll, pitch, yaw) of the axis motion at `x` as a 6 x 12 matrix on the
    unknowns of the element holding `x`, and those 12 global unknowns: linear axial and torsion,
    the element's interdependent interpolation in bending (pitch = -psi, yaw = theta)."""
    e = beam_mesh.element_at(x)
    x1, x2 = beam_mesh.x[e], beam_mesh.x[e + 1]
    l, xi = x2 - x1, (x - x1) / (x2 - x1)
    section = beam_mesh.sections[e]
    rows = np.zeros((6, 12))
    rows[0, [0, 6]] = rows[3, [3, 9]] = (1 - xi, xi)
    for shear, bend, (w_row, r_row), index, signs in (
            (section.vertical_shear_stiffness, section.vertical_bending_stiffness, (2, 4), [2, 4, 8, 10],
             [1, -1, 1, -1]),
            (section.lateral_shear_stiffness, section.lateral_bending_stiffness, (1, 5), [1, 5, 7, 11], [1, 1, 1, 1])):
        phi = 0.0 if np.isinf(shear) else 12.0 * bend / (shear * l * l)
        n_w, n_psi, _ = _bending_shapes(xi, l, phi)
        rows[w_row, index] = n_w * signs
        rows[r_row, index] = n_psi * signs * (-1.0 if r_row == 4 else 1.0)
    return rows, np.concatenate([fe.node_dofs(e), fe.node_dofs(e + 1)])


def _validate_points(points: Mapping[str, Sequence[float]], length: float, structure: str) -> dict[str, np.ndarray]:
    out = {}
    if len(points) > 10_000:
        raise ModelError(f"{structure}: field 'nodes' has {len(points)} points: expected at most 10000")
    for name, p in points.items():
        try:
            q = np.array(p, dtype=float)
        except (TypeError, ValueError):
            q = None
        if q is None or q.shape != (3,) or not np.all(np.isfinite(q)):
            raise ModelError(f"{structure}: field 'nodes[{name!r}]' = {p!r} is invalid: expected (x, y, z) in m")
        if not -length / 2 - 1e-9 <= q[0] <= length / 2 + 1e-9:
            raise ModelError(f"{structure}: field 'nodes[{name!r}]' has x = {q[0]:g} m: expected -{length / 2:g} .. "
                             f"{length / 2:g} m (on the carbody)")
        out[str(name)] = q
    return out


def classify_beam_modes(beam_mesh: BeamMesh, m, shapes: np.ndarray) -> tuple[str, ...]:
    """Names from the kinetic-energy share of each family of unknowns (axial, lateral,
    vertical, torsion), numbered per family in ascending frequency: "vertical_bending_1", ..."""
    n_nodes = beam_mesh.x.size
    shares = []
    for _, rows in FAMILIES:
        mask = np.zeros(6 * n_nodes)
        for r in rows:
            mask[r::6] = 1.0
        part = shapes * mask[:, None]
        shares.append(np.einsum("ij,ij->j", part, m @ part))
    family = np.argmax(np.array(shares), axis=0)
    counts = [0] * len(FAMILIES)
    names = []
    for f in family:
        counts[f] += 1
        names.append(f"{FAMILIES[f][0]}_{counts[f]}")
    return tuple(names)


def beam_carbody(beam: CarbodyBeam, nodes: Mapping[str, Sequence[float]] | None = None, modes: int = 10,
                 damping_ratio: float = 0.02, name: str = "carbody") -> ModalData:
    """The beam's first `modes` free-free elastic modes as :class:`ModalData`, with interface
    nodes at the points `nodes` (name: (x, y, z) from the axis at mid-length [m]); all modes get
    `damping_ratio`. Mass and inertia are those of the mesh's consistent mass matrix."""
    structure = "carbody beam"
    points = _validate_points(nodes or {}, beam.length, structure)
    beam_mesh = mesh(beam)
    k, m = assemble(beam_mesh)
    frequencies, shapes = fe.free_free_modes(k, m, modes, structure)
    shapes = fe.sign_convention(shapes)
    positions = np.zeros((beam_mesh.x.size, 3))
    positions[:, 0] = beam_mesh.x
    props = fe.mass_properties(m, positions)
    interface = []
    for label, p in points.items():
        rows, dofs = interpolation(beam_mesh, p[0])
        at_axis = rows @ shapes[dofs]
        interface.append(InterfaceNode(label, p - props.centre_of_gravity,
                                       fe.offset_shapes(at_axis, np.array([0.0, p[1], p[2]]))))
    return ModalData(mass=props.mass, inertia=props.inertia, frequencies=frequencies,
                     damping_ratios=np.full(frequencies.size, float(damping_ratio)),
                     mode_names=classify_beam_modes(beam_mesh, m, shapes), nodes=tuple(interface), name=name,
                     source=f"raildyn.modal.beam_carbody: free-free Timoshenko beam, L = {beam.length:g} m, "
                            f"{len(beam_mesh.sections)} elements", centre_of_gravity=props.centre_of_gravity)

