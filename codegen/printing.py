"""Deterministic expression printing for the emitters: C99 and numpy, with common subexpressions.

Both printers see the same expressions; only the spelling differs. Temporaries are named
``pdtk_t0, pdtk_t1, ...`` in the order sympy's ``cse`` returns them, which depends only on the
expressions, so the same derivation always prints the same text.
"""

from __future__ import annotations

import keyword
from collections.abc import Sequence

import sympy as sp
from sympy.printing.c import C99CodePrinter
from sympy.printing.numpy import NumPyPrinter

PI_LITERAL = "3.141592653589793238462643383279503"
E_LITERAL = "2.718281828459045235360287471352662"


class CPrinter(C99CodePrinter):
    """C99 without POSIX extensions: no ``M_PI``; Piecewise as one-line nested ternaries."""

    def _print_Pi(self, expr):
        return PI_LITERAL

    def _print_Exp1(self, expr):
        return E_LITERAL

    def _print_NaN(self, expr):
        return "NAN"

    def _print_Piecewise(self, expr):
        *branches, (last_expr, last_cond) = expr.args
        if last_cond != sp.true:
            branches.append((last_expr, last_cond))
            tail = "NAN"
        else:
            tail = self._print(last_expr)
        text = tail
        for e, c in reversed(branches):
            text = f"(({self._print(c)}) ? ({self._print(e)}) : ({text}))"
        return text

    def _print_BooleanTrue(self, expr):
        return "1"

    def _print_BooleanFalse(self, expr):
        return "0"


class NumpyPrinter(NumPyPrinter):
    """numpy spelling, fully qualified (``numpy.sin``) so the generated module needs one import."""

    def __init__(self):
        super().__init__({"fully_qualified_modules": True, "allow_unknown_functions": False})

    def _print_Pi(self, expr):
        return "numpy.pi"

    def _print_Exp1(self, expr):
        return "numpy.e"


def identifier(name: str, taken: set[str], fallback: str) -> str:
    """A valid, unused Python/C identifier for ``name`` (``fallback`` if ``name`` is not one)."""
    reserved = {
        "numpy",
        "functools",
        "x",
        "p",
        "s",
        "out",
        "shape",
        "int",
        "double",
        "float",
        "const",
        "return",
        "static",
        "struct",
        "void",
        "NAN",
    }
    cand = name if name.isidentifier() and not keyword.iskeyword(name) else fallback
    while cand in taken or cand in reserved or cand.startswith("pdtk_"):
        cand = cand + "_"
    taken.add(cand)
    return cand


def common_subexpressions(exprs: Sequence[sp.Expr]) -> tuple[list[tuple[sp.Symbol, sp.Expr]], list[sp.Expr]]:
    """``sympy.cse`` with pdtk's temporary names; returns (temporaries, reduced expressions)."""
    temps, reduced = sp.cse(list(exprs), symbols=sp.numbered_symbols("pdtk_t"), order="canonical")
    return temps, reduced


def header_lines(system, state_slot, param_slot, section_label: str) -> list[str]:
    """What a generated file says about its model: state slots, parameters, guards, section, notes.

    ``state_slot(i)`` and ``param_slot(j, param)`` spell a slot in the target language.
    """
    lines = ["State:"]
    for i, sym in enumerate(system.state):
        doc = system.state_doc[i] if i < len(system.state_doc) else str(sym)
        lines.append(f"  {state_slot(i)} = {doc}")
    lines.append("Parameters (-> symbol of the derivation, and the seed's notation):")
    for j, prm in enumerate(system.params):
        lines.append(
            f"  {param_slot(j, prm)} -> {prm.symbol} ({prm.seed_notation or prm.symbol}): {prm.meaning}; "
            f"{prm.domain.describe()}; default {prm.default!r}"
        )
    lines.append("Guards (event when direction*g goes from <= 0 to > 0; then the reset applies):")
    for k, g in enumerate(system.guards):
        lines.append(f"  {k} {g.name} (direction {g.direction:+d}{', terminal' if g.terminal else ''}): {g.doc}")
    if system.section is not None:
        lines.append(f"{section_label}: {system.section.doc}")
    lines += list(system.notes)
    return lines


def domain_checks(params, slot, printer, isfinite: str, conjunction: str) -> list[str]:
    """One check per parameter (finite and in its domain) and per constraint, printed for a target."""
    mapping = {prm.symbol: sp.Symbol(slot(j, prm)) for j, prm in enumerate(params)}
    checks = []
    for j, prm in enumerate(params):
        cond = prm.domain.condition(sp.Symbol(slot(j, prm)))
        text = f"{isfinite}({slot(j, prm)})"
        if cond != sp.true:
            text += f" {conjunction} ({printer.doprint(cond)})"
        checks.append(text)
    for c in params.constraints:
        checks.append(f"({printer.doprint(c.condition.xreplace(mapping))})")
    return checks


def check_free_symbols(exprs: Sequence[sp.Expr], allowed: set[sp.Symbol], where: str) -> None:
    """Refuse to emit an expression whose symbols are not all arguments of the function."""
    missing = set()
    for e in exprs:
        missing |= sp.sympify(e).free_symbols - allowed
    if missing:
        raise ValueError(f"{where}: {sorted(map(str, missing))} missing from the argument sequences")
