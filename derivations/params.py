"""Parameter declarations: symbol, meaning, default, allowed range and the seed's value.

This is the one place where parameters are validated. Every entry point (CLI, Python API, claims,
code generation) resolves user values through :meth:`ParamSet.resolve` before any computation, and
the generated C gets the same checks emitted from these declarations.
"""

from __future__ import annotations

import ast
import math
import operator
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

import sympy as sp

from pdtk.errors import ParameterError


@dataclass(frozen=True)
class Domain:
    """A real interval, optionally restricted to integers. ``None`` means unbounded."""

    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    integer: bool = False
    low_text: str | None = None  # how to print the bound, e.g. "pi/2"
    high_text: str | None = None

    def describe(self) -> str:
        kind = "an integer" if self.integer else "a finite number"
        lo = self.low_text or (None if self.low is None else f"{self.low:g}")
        hi = self.high_text or (None if self.high is None else f"{self.high:g}")
        if lo is not None and hi is not None:
            return f"{kind} in {'(' if self.low_open else '['}{lo}, {hi}{')' if self.high_open else ']'}"
        if lo is not None:
            return f"{kind} {'>' if self.low_open else '>='} {lo}"
        if hi is not None:
            return f"{kind} {'<' if self.high_open else '<='} {hi}"
        return kind

    def contains(self, value: float) -> bool:
        if not math.isfinite(value):
            return False
        if self.integer and value != round(value):
            return False
        if self.low is not None and (value < self.low or (self.low_open and value == self.low)):
            return False
        if self.high is not None and (value > self.high or (self.high_open and value == self.high)):
            return False
        return True

    def condition(self, x: sp.Expr) -> sp.Boolean:
        """The domain as a sympy condition on ``x`` (finiteness excluded), for the code emitters."""
        parts = []

        def exact(v: float) -> sp.Expr:  # 17 digits: the printed bound is the same double
            return sp.Integer(int(v)) if float(v).is_integer() else sp.Float(repr(float(v)), 17)

        if self.integer:
            parts.append(sp.Eq(x, sp.floor(x)))
        if self.low is not None:
            parts.append(x > exact(self.low) if self.low_open else x >= exact(self.low))
        if self.high is not None:
            parts.append(x < exact(self.high) if self.high_open else x <= exact(self.high))
        return sp.And(*parts)


@dataclass(frozen=True)
class SeedRef:
    """A value as printed in a seed, with its place (chapter, equation, table or figure)."""

    value: str
    place: str


@dataclass(frozen=True)
class Param:
    """One model parameter.

    ``name`` is what users type (``--param slope=0.2``); ``symbol`` is the seed's notation used in
    the derivation (``alpha``); ``seed_notation`` is how the seed writes it (``α``, ``2J``).
    """

    name: str
    symbol: sp.Symbol
    meaning: str
    default: float
    domain: Domain
    seed_notation: str = ""
    seed: SeedRef | None = None


@dataclass(frozen=True)
class Constraint:
    """A condition on several parameters, e.g. positive definiteness ``A*B > C**2``.

    ``condition`` is a sympy relation in the parameter symbols, so the same check is emitted into
    generated code.
    """

    description: str
    condition: sp.Basic
    names: tuple[str, ...]


class Params(Mapping[str, float]):
    """Validated parameter values, in declaration order. Immutable."""

    def __init__(self, pset: ParamSet, values: dict[str, float]):
        self._pset = pset
        self._values = values

    def __getitem__(self, key: str) -> float:
        return self._values[key]

    def __iter__(self):
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)

    def __repr__(self) -> str:
        inner = ", ".join(f"{k}={v!r}" for k, v in self._values.items())
        return f"Params({inner})"

    def __hash__(self) -> int:
        return hash(tuple(self._values.items()))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Params) and self._values == other._values

    @property
    def vector(self) -> list[float]:
        """Values in declaration order: the layout of the generated ``params`` struct / array."""
        return list(self._values.values())

    def subs(self) -> dict[sp.Symbol, sp.Expr]:
        """Map symbol -> exact sympy number (integers stay integers, floats become Floats)."""
        out = {}
        for p in self._pset:
            v = self._values[p.name]
            out[p.symbol] = sp.Integer(int(v)) if p.domain.integer else sp.Float(v, 30)
        return out

    def replace(self, **changes: float) -> Params:
        """A copy with some values changed, validated again."""
        return self._pset.resolve({**self._values, **changes})


_BINOPS = {
    ast.Add: operator.add,
    ast.Sub: operator.sub,
    ast.Mult: operator.mul,
    ast.Div: operator.truediv,
    ast.Pow: operator.pow,
}
_NAMES = {"pi": math.pi, "e": math.e}


def parse_number(text: str) -> float:
    """Parse a number or a small arithmetic expression such as ``pi/15`` or ``2/16``.

    Only numbers, ``pi``, ``e``, ``+ - * / **`` and parentheses are accepted.
    """

    def ev(node: ast.AST) -> float:
        if isinstance(node, ast.Expression):
            return ev(node.body)
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) and not isinstance(node.value, bool):
            return float(node.value)
        if isinstance(node, ast.Name) and node.id in _NAMES:
            return _NAMES[node.id]
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            v = ev(node.operand)
            return -v if isinstance(node.op, ast.USub) else v
        if isinstance(node, ast.BinOp) and type(node.op) in _BINOPS:
            return _BINOPS[type(node.op)](ev(node.left), ev(node.right))
        raise ValueError

    try:
        return float(ev(ast.parse(text.strip(), mode="eval")))
    except (SyntaxError, ValueError, ZeroDivisionError, OverflowError, TypeError):
        raise ValueError(f"cannot read {text!r} as a number (numbers, pi, + - * / ** and parentheses)") from None


@dataclass(frozen=True)
class ParamSet:
    """The declared parameters of a model, plus cross-parameter constraints."""

    params: tuple[Param, ...]
    constraints: tuple[Constraint, ...] = field(default=())
    model: str = ""

    def __iter__(self):
        return iter(self.params)

    def __len__(self) -> int:
        return len(self.params)

    @property
    def names(self) -> list[str]:
        return [p.name for p in self.params]

    @property
    def symbols(self) -> list[sp.Symbol]:
        return [p.symbol for p in self.params]

    def __getitem__(self, name: str) -> Param:
        for p in self.params:
            if p.name == name:
                return p
        raise KeyError(name)

    def defaults(self) -> Params:
        return self.resolve({})

    def resolve(self, values: Mapping[str, object] | Iterable[str] | None = None) -> Params:
        """Validate ``values`` (a mapping, or ``name=value`` strings) and fill in defaults.

        Every problem is collected and reported at once in one :class:`ParameterError`.
        """
        if values is None:
            values = {}
        if not isinstance(values, Mapping):
            values = self.parse_assignments(values)
        where = f" of model `{self.model}`" if self.model else ""
        problems: list[str] = []
        unknown = [k for k in values if k not in self.names]
        for k in unknown:
            problems.append(f"unknown parameter `{k}`{where}; known parameters: {', '.join(self.names)}")
        out: dict[str, float] = {}
        for p in self.params:
            raw = values.get(p.name, p.default)
            try:
                v = parse_number(raw) if isinstance(raw, str) else float(raw)
            except (TypeError, ValueError):
                problems.append(f"parameter `{p.name}` ({p.meaning}) must be {p.domain.describe()}; got {raw!r}")
                continue
            if not p.domain.contains(v):
                problems.append(f"parameter `{p.name}` ({p.meaning}) must be {p.domain.describe()}; got {raw!r}")
                continue
            out[p.name] = float(int(round(v))) if p.domain.integer else v
        if not problems:
            values_by_symbol = {p.symbol: out[p.name] for p in self.params}
            for c in self.constraints:
                if not bool(c.condition.subs(values_by_symbol)):
                    got = ", ".join(f"{n}={out[n]!r}" for n in c.names)
                    problems.append(
                        f"parameters {', '.join('`' + n + '`' for n in c.names)} must satisfy "
                        f"{c.description}; got {got}"
                    )
        if problems:
            raise ParameterError(problems)
        return Params(self, out)

    def parse_assignments(self, items: Iterable[str]) -> dict[str, str]:
        """Turn ``["n=6", "slope=pi/15"]`` into a mapping; malformed items raise ParameterError."""
        out: dict[str, str] = {}
        problems = []
        for item in items:
            name, sep, value = str(item).partition("=")
            if not sep or not name.strip() or not value.strip():
                problems.append(f"parameter assignment {item!r} must look like name=value")
                continue
            out[name.strip()] = value.strip()
        if problems:
            raise ParameterError(problems)
        return out
