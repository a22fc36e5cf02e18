"""The hybrid-system description every model produces and every other layer reads.

A :class:`HybridSystem` is a flow ``x' = f(x, p)`` plus guards (events) with a crossing direction,
each paired with a reset (impact map), plus an optional Poincaré-section chart. It holds sympy
expressions only; code generators and numerics turn it into C, numpy or scipy callables.

Conventions (shared with ``scipy.integrate.solve_ivp``): a guard fires when its expression ``g``
crosses zero in its ``direction`` (+1: from negative to positive, -1: from positive to negative).
A guard may carry an ``armed`` expression: the event counts only where ``armed > 0`` (for example
"stance leg past the slope normal", which skips the scuffing root of a walker).
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass, field

import sympy as sp

from pdtk.derivations.params import ParamSet

__all__ = ["Guard", "Section", "Output", "HybridSystem", "Guess", "Model"]


@dataclass(frozen=True)
class Guard:
    """An event ``g(x) = 0`` crossed in ``direction``, and the reset ``x+ = reset(x-)`` it triggers.

    ``terminal`` guards end one step of the return map (after their reset); non-terminal guards
    apply their reset and the flow continues. ``returns`` is False for a terminal event that does
    not lead back to the Poincare section (a walker falling): the section map reports it as a
    failure instead of a new section point.
    """

    name: str
    expr: sp.Expr
    direction: int
    reset: sp.Matrix
    doc: str = ""
    armed: sp.Expr | None = None
    terminal: bool = True
    returns: bool = True

    def __post_init__(self):
        if self.direction not in (-1, 1):
            raise ValueError(f"guard `{self.name}`: direction must be +1 or -1")


@dataclass(frozen=True)
class Section:
    """A chart of the Poincaré section: section coordinates ``s`` <-> full state ``x``.

    ``to_section`` gives ``s`` as expressions of the state; ``from_section`` gives the state as
    expressions of ``coords``. The return map in section coordinates is
    ``s -> to_section(return_map(from_section(s)))``.
    """

    coords: tuple[sp.Symbol, ...]
    to_section: sp.Matrix
    from_section: sp.Matrix
    doc: str = ""


@dataclass(frozen=True)
class Output:
    """A named expression of the state the simulators also evaluate (a contact point on the
    ground, the energy, a first integral): for plotting and for monitoring conservation."""

    name: str
    expr: sp.Expr
    doc: str = ""


@dataclass(frozen=True)
class HybridSystem:
    """Flow, guards/resets and section of one model, as sympy expressions."""

    name: str
    params: ParamSet
    state: tuple[sp.Symbol, ...]
    rhs: sp.Matrix
    guards: tuple[Guard, ...]
    section: Section | None = None
    energy: sp.Expr | None = None
    eom: object | None = None  # the EquationsOfMotion it came from (mass matrix, forcing)
    state_doc: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()
    outputs: tuple[Output, ...] = ()  # a pure flow (no impacts) has guards=() and may still have outputs

    @property
    def nx(self) -> int:
        return len(self.state)

    @property
    def param_symbols(self) -> list[sp.Symbol]:
        return self.params.symbols

    def guard(self, name: str) -> Guard:
        for g in self.guards:
            if g.name == name:
                return g
        raise KeyError(name)

    @functools.cached_property
    def rhs_jacobian(self) -> sp.Matrix:
        """``df/dx``, for variational equations."""
        return self.rhs.jacobian(list(self.state))

    def guard_rate(self, guard: Guard) -> sp.Expr:
        """``dg/dt = grad(g) . f`` along the flow (event refinement, saltation matrices)."""
        grad = sp.Matrix([guard.expr]).jacobian(list(self.state))
        return sp.simplify((grad * self.rhs)[0])

    def check_symbols(self) -> None:
        """Every free symbol must be a state or a parameter (or a section coordinate in its chart)."""
        allowed = set(self.state) | set(self.param_symbols)
        exprs = [("rhs", self.rhs)]
        for g in self.guards:
            exprs += [(f"guard {g.name}", sp.Matrix([g.expr])), (f"reset {g.name}", g.reset)]
            if g.armed is not None:
                exprs.append((f"armed {g.name}", sp.Matrix([g.armed])))
        if self.section is not None:
            exprs.append(("to_section", self.section.to_section))
        exprs += [(f"output {o.name}", sp.Matrix([o.expr])) for o in self.outputs]
        for where, e in exprs:
            extra = e.free_symbols - allowed
            if extra:
                raise ValueError(
                    f"{self.name}: {where} has symbols that are neither state nor parameter: {sorted(map(str, extra))}"
                )
        if self.section is not None:
            extra = self.section.from_section.free_symbols - set(self.section.coords) - set(self.param_symbols)
            if extra:
                raise ValueError(f"{self.name}: from_section has unknown symbols {sorted(map(str, extra))}")


@dataclass(frozen=True)
class Guess:
    """A starting point for a fixed-point search of the section map.

    ``expected`` holds closed-form values (section coordinates, multipliers, period) when the model
    has them, so reports can show analytic and numeric side by side. ``has_period`` is False for
    degenerate fixed points such as a wheel at rest on two spokes (zero-time orbit).
    """

    label: str
    section: tuple[float, ...]
    note: str = ""
    expected: dict = field(default_factory=dict)
    has_period: bool = True
    jacobian: str = "variational"  # or "fd" where the chart is singular at the fixed point
    # parameter values at which ``section`` is accurate (empty: the target's); a fixed point found
    # there is carried to the target along the straight path in parameter space by continuation
    anchor: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Model:
    """The registry entry of a model: cheap metadata plus a cached derivation.

    ``derive()`` builds the :class:`HybridSystem` from the physics (slow, cached); ``params`` and the
    metadata are available without deriving anything.
    """

    name: str
    title: str
    source: str
    params: ParamSet
    build: Callable[[], HybridSystem]
    closed_forms: Callable[[], object] | None = None
    guesses: Callable[[object], list[Guess]] | None = None
    doc: str = ""
    parent: str | None = None
    fixed: dict[str, float] = field(default_factory=dict)

    def derive(self) -> HybridSystem:
        return _cached_build(self.build)

    def closed(self):
        if self.closed_forms is None:
            raise AttributeError(f"model `{self.name}` has no closed forms")
        return _cached_build(self.closed_forms)


@functools.cache
def _cached_build(fn: Callable[[], object]) -> object:
    system = fn()
    if isinstance(system, HybridSystem):
        system.check_symbols()
    return system
