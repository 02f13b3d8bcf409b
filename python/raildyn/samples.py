"""Small models shared by the verification manual, the tests, the examples and the benchmarks
(as Pinocchio's sample models): each is hand-computable; their closed-form solutions are in
:mod:`raildyn.references`."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from raildyn.model import Model, ModelBuilder


def single_mass(mass: float, stiffness: float, damping: float = 0.0, gravity: float = 0.0) -> Model:
    """A mass on a vertical spring-damper to ground: body ``mass`` (dof z), marker ``mass_cg``,
    element ``spring``."""
    b = ModelBuilder(gravity=gravity)
    b.add_rigid_body("mass", mass=mass, dofs=["z"])
    b.add_marker("mass_cg", "mass")
    b.add_ground_marker("ground")
    b.add_spring_damper("spring", "ground", "mass_cg", stiffness=(0.0, 0.0, stiffness), damping=(0.0, 0.0, damping))
    return b.finalize()


def chain(n: int, mass: float, stiffness: float, damping: float = 0.0, gravity: float = 0.0) -> Model:
    """Fixed-free chain of `n` equal masses (dof z): ground - k - m_0 - k - m_1 ... - m_{n-1}.
    Bodies ``m{i}``, elements ``k{i}`` (k0 to ground)."""
    if n < 1:
        raise ValueError("chain: n must be >= 1")
    b = ModelBuilder(gravity=gravity)
    b.add_ground_marker("ground")
    previous = "ground"
    for i in range(n):
        b.add_rigid_body(f"m{i}", mass=mass, dofs=["z"], position=(0.0, 0.0, -float(i)))
        b.add_marker(f"m{i}_cg", f"m{i}")
        b.add_spring_damper(f"k{i}", previous, f"m{i}_cg", stiffness=(0.0, 0.0, stiffness),
                            damping=(0.0, 0.0, damping))
        previous = f"m{i}_cg"
    return b.finalize()


@dataclass(frozen=True)
class AbsorberParameters:
    """Main mass m1 on k1 (the carbody mode) with an absorber m2 on k2, c2 (the equipment),
    seed 002 eq. (1)-(2). Defaults: seed 002 Tab. 3 (m2 = 6400 kg, mu = 0.196,
    f_a = 11.625 Hz, gamma_opt = 0.9144, i.e. f_d = 10.63 Hz)."""

    m2: float = 6400.0
    mu: float = 0.196
    f_main: float = 11.625
    gamma: float = 0.9144
    xi: float = 0.1

    @property
    def m1(self) -> float:
        return self.m2 / self.mu

    @property
    def k1(self) -> float:
        return self.m1 * (2 * np.pi * self.f_main) ** 2

    @property
    def k2(self) -> float:
        return self.m2 * (2 * np.pi * self.gamma * self.f_main) ** 2

    @property
    def c2(self) -> float:
        return 2.0 * self.xi * np.sqrt(self.m2 * self.k2)


def absorber(p: AbsorberParameters, force_amplitude: float = 0.0, force_frequency: float = 0.0) -> Model:
    """The 2-DOF main-mass/absorber model: bodies ``main`` and ``absorber`` (dof z), elements
    ``main_spring`` (k1), ``absorber_mount`` (k2, c2) and, with a force, ``excitation`` on the
    main mass: F0 sin(2 pi f t)."""
    b = ModelBuilder(gravity=0.0)
    b.add_rigid_body("main", mass=p.m1, dofs=["z"])
    b.add_rigid_body("absorber", mass=p.m2, dofs=["z"], position=(0.0, 0.0, 0.5))
    b.add_marker("main_cg", "main")
    b.add_marker("absorber_cg", "absorber")
    b.add_ground_marker("ground")
    b.add_spring_damper("main_spring", "ground", "main_cg", stiffness=(0.0, 0.0, p.k1))
    b.add_spring_damper("absorber_mount", "main_cg", "absorber_cg", stiffness=(0.0, 0.0, p.k2),
                        damping=(0.0, 0.0, p.c2))
    if force_amplitude:
        b.add_harmonic_force("excitation", "main_cg", amplitude=(0.0, 0.0, force_amplitude),
                             frequency=force_frequency)
    return b.finalize()


def sprung_wheel(builder: ModelBuilder, rail, x0: float, speed: float, load: float, mass: float = 900.0,
                 contact_stiffness: float = 1.2e9, name: str = "wheel") -> str:
    """A moving oscillator, the classic test vehicle of track models: a wheel (`mass` [kg], dof
    z) under a constant `load` [N], on a linear contact spring (`contact_stiffness` [N/m], of the
    order of a linearised Hertz spring) to a point travelling along `rail` (a flexible
    :class:`raildyn.track.Rail` or a :class:`raildyn.track.RigidRail`). Markers ``{name}_contact``
    and ``{name}_bottom``; the contact spring ``{name}_rail`` (fz: wheel-rail force, compression
    positive)."""
    from raildyn import track

    contact = track.add_rail_point(builder, f"{name}_contact", rail, x0, speed)
    builder.add_rigid_body(name, mass=mass, dofs=["z"], position=(0.0, getattr(rail, "y", 0.0), -0.46))
    bottom = builder.add_marker(f"{name}_bottom", name)
    builder.add_constant_force(f"{name}_load", bottom, (0, 0, load))
    return builder.add_spring_damper(f"{name}_rail", contact, bottom, stiffness=(0.0, 0.0, contact_stiffness))
