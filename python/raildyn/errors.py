"""Exceptions raised by raildyn (also by its compiled core)."""

from __future__ import annotations


class RaildynError(Exception):
    """Base class of raildyn's errors."""


class ModelError(RaildynError, ValueError):
    """Invalid input: the message names the element, the field, the value and what was expected."""


class SolverError(RaildynError, RuntimeError):
    """A numerical solver failed (return code, Newton not converged, singular matrix)."""


class DivergenceError(SolverError):
    """The state of a run became non-finite.

    Attributes:
        time: simulated time of the failure [s].
        component: the body or force element whose state was non-finite.
    """

    def __init__(self, message: str, time: float | None = None, component: str | None = None):
        super().__init__(message)
        self.time = time
        self.component = component
