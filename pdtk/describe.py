"""What ``pdtk derive`` prints: a model's derived equations, hybrid structure and closed forms."""

from __future__ import annotations

import sympy as sp

from pdtk.derivations.hybrid import Model


def describe(model: Model, latex: bool = False) -> dict:
    """Derive ``model`` and return its equations as strings (``text`` holds the human report)."""
    fmt = sp.latex if latex else sp.sstr
    system = model.derive()
    info: dict = {
        "model": model.name,
        "title": model.title,
        "source": model.source,
        "parameters": {
            p.name: {
                "symbol": str(p.symbol),
                "seed_notation": p.seed_notation,
                "meaning": p.meaning,
                "range": p.domain.describe(),
            }
            for p in model.params
        },
        "state": [str(s) for s in system.state],
    }
    lines = [f"{model.name}: {model.title} ({model.source})", "", "parameters:"]
    for p in model.params:
        lines.append(f"  {p.name} = {p.symbol} ({p.seed_notation}): {p.meaning}; {p.domain.describe()}")
    lines += ["", "state: " + ", ".join(system.state_doc or [str(s) for s in system.state])]
    if system.eom is not None:
        eom = system.eom
        info["equations_of_motion"] = {
            "method": eom.method,
            "mass_matrix": fmt(eom.mass_matrix),
            "forcing": fmt(eom.forcing),
        }
        lines += [
            "",
            f"equations of motion ({_method_name(eom.method)}): M u' = F with q' = u",
            f"  M = {fmt(eom.mass_matrix)}",
            f"  F = {fmt(eom.forcing)}",
        ]
    info["rhs"] = [fmt(e) for e in system.rhs]
    lines += ["", "first-order form x' = f(x):"] + [f"  {s}' = {fmt(e)}" for s, e in zip(system.state, system.rhs)]
    if system.energy is not None:
        info["energy"] = fmt(system.energy)
        lines += ["", f"energy (first integral between events): E = {fmt(system.energy)}"]
    info["guards"] = []
    lines += ["", "guards (event when direction*g crosses zero upward) and resets:"]
    for g in system.guards:
        info["guards"].append(
            {
                "name": g.name,
                "g": fmt(g.expr),
                "direction": g.direction,
                "reset": [fmt(e) for e in g.reset],
                "doc": g.doc,
            }
        )
        lines.append(f"  {g.name}: g = {fmt(g.expr)}, direction {g.direction:+d}  ({g.doc})")
        lines += [f"      {s}+ = {fmt(e)}" for s, e in zip(system.state, g.reset)]
    if not system.guards:
        lines.append("  none (a pure flow)")
    if system.outputs:
        info["outputs"] = {o.name: fmt(o.expr) for o in system.outputs}
        lines += ["", "outputs:"] + [f"  {o.name} = {fmt(o.expr)}  ({o.doc})" for o in system.outputs]
    if system.section is not None:
        sec = system.section
        info["section"] = {
            "coords": [str(c) for c in sec.coords],
            "to_section": [fmt(e) for e in sec.to_section],
            "from_section": [fmt(e) for e in sec.from_section],
            "doc": sec.doc,
        }
        lines += ["", f"Poincare section: {sec.doc}"]
        lines += [f"  {c} = {fmt(e)}" for c, e in zip(sec.coords, sec.to_section)]
    if model.closed_forms is not None:
        closed = model.closed()
        summary = closed.summary()
        info["closed_forms"] = {k: fmt(v) for k, v in summary.items()}
        lines += ["", "closed forms:"] + [f"  {k}: {fmt(v)}" for k, v in summary.items()]
    info["text"] = "\n".join(lines)
    return info


def _method_name(method: str) -> str:
    """``kane`` -> ``Kane's method``; ``kane, with ...`` -> ``Kane's method, with ...``."""
    name, _, rest = method.partition(",")
    return f"{name.strip().capitalize()}'s method" + (f",{rest}" if rest else "")
