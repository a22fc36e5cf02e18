"""The claim registry: what the analysis states, checked against independent numerics and the seed.

A :class:`Claim` has up to three values:

* ``analytic``: the closed form (or series) pdtk derived, evaluated (mpmath where digits matter);
* ``numeric``: an independent computation (scipy integration, the generated C/numpy simulator);
* ``seed``: the value the seed prints, with its place (chapter, equation, table or figure); when
  the seed gives a formula rather than a number, ``seed_formula`` evaluates the formula exactly as
  printed and ``seed.value`` names it.

It passes when analytic and numeric agree within ``tol`` (absolute, plus ``rtol`` relative) and the
seed's printed digits agree with pdtk's value (half a unit in the last printed digit, unless the
claim states a tolerance). A claim marked ``seed_wrong`` documents a seed error: it passes only if
the seed *disagrees* with pdtk's value while analytic and numeric agree, so the table shows
"seed wrong" with the corrected value. Claims live next to each other per model in
``pdtk/claims/<model>.py`` (the CLI and the claim registry are the layer that ties derivations,
numerics and generated code together, so derivations never import numerics).
"""

from __future__ import annotations

import importlib
import math
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass, field

import mpmath

from pdtk.derivations.params import SeedRef

Value = float | str | None

PASS, FAIL, SEED_WRONG, ERROR = "pass", "FAIL", "seed wrong", "ERROR"


@dataclass(frozen=True)
class Claim:
    id: str
    title: str
    analytic: Callable[[], object] | None = None
    numeric: Callable[[], object] | None = None
    seed: SeedRef | None = None
    seed_formula: Callable[[], float] | None = None
    tol: float = 1e-9
    rtol: float = 0.0
    seed_tol: float | None = None
    seed_wrong: bool = False
    analytic_label: str = ""
    numeric_label: str = ""
    note: str = ""
    slow: bool = False
    model: str = ""


@dataclass
class ClaimResult:
    claim: Claim
    status: str
    analytic: Value
    numeric: Value
    error: float | None
    seed_error: float | None
    seconds: float
    message: str = ""
    extras: dict = field(default_factory=dict)

    def as_dict(self) -> dict:
        c = self.claim
        return {
            "id": c.id,
            "model": c.model,
            "title": c.title,
            "status": self.status,
            "seed": None
            if c.seed is None
            else {
                "value": self.extras.get("seed_value", c.seed.value),
                "place": c.seed.place,
                **({"formula": c.seed.value} if c.seed_formula else {}),
            },
            "analytic": self.analytic,
            "analytic_method": c.analytic_label,
            "numeric": self.numeric,
            "numeric_method": c.numeric_label,
            "error": self.error,
            "seed_error": self.seed_error,
            "tolerance": c.tol,
            "rtol": c.rtol,
            "seconds": round(self.seconds, 3),
            "message": self.message,
            "note": c.note,
        }


def printed_tolerance(text: str) -> float:
    """Half a unit in the last printed digit of ``text`` ("0.7542" -> 5e-5; "16/15" -> exact)."""
    t = text.strip().lower()
    if "e" in t and not any(ch.isalpha() and ch != "e" for ch in t):
        mant, _, exp = t.partition("e")
        return printed_tolerance(mant) * 10.0 ** int(exp)
    if "." in t:
        decimals = len(t.split(".")[1].rstrip())
        return 0.5 * 10.0 ** (-decimals) * (1 + 1e-9)
    return 1e-12 if t.lstrip("-").isdigit() else 0.0


def _as_value(v) -> Value:
    if v is None or isinstance(v, str):
        return v
    if isinstance(v, (mpmath.mpf, mpmath.mpc)):
        return float(v.real) if isinstance(v, mpmath.mpc) else float(v)
    return float(v)


def _seed_number(text: str) -> float | None:
    from pdtk.derivations.params import parse_number

    try:
        return parse_number(text)
    except ValueError:
        return None


def evaluate(claim: Claim) -> ClaimResult:
    """Run one claim and decide its status."""
    t0 = time.perf_counter()
    try:
        a = _as_value(claim.analytic()) if claim.analytic else None
        n = _as_value(claim.numeric()) if claim.numeric else None
        seed_value = _as_value(claim.seed_formula()) if claim.seed_formula else None
    except Exception as exc:  # a claim that cannot be computed is a failure, shown with its reason
        return ClaimResult(
            claim,
            ERROR,
            None,
            None,
            None,
            None,
            time.perf_counter() - t0,
            f"{type(exc).__name__}: {exc}",
            {"traceback": traceback.format_exc()},
        )
    dt = time.perf_counter() - t0
    ok, msgs = True, []
    err = None
    if a is not None and n is not None:
        if isinstance(a, str) or isinstance(n, str):
            err = 0.0 if a == n else 1.0
            ok &= a == n
            if a != n:
                msgs.append(f"analytic {a!r} != numeric {n!r}")
        else:
            err = abs(a - n)
            bound = claim.tol + claim.rtol * abs(a)
            if not (err <= bound):
                ok = False
                msgs.append(f"|analytic - numeric| = {err:.3g} > {bound:.3g}")
    ref = a if a is not None else n
    seed_err = None
    status = PASS
    if claim.seed is not None:
        if ref is None:
            ok, msgs = False, msgs + ["no value to compare with the seed"]
        elif isinstance(ref, str):
            agree = ref == claim.seed.value
            seed_err = 0.0 if agree else 1.0
            if claim.seed_wrong:
                status = SEED_WRONG if agree is False else status
                if agree:
                    ok, msgs = False, msgs + ["seed marked wrong but agrees"]
            elif not agree:
                ok, msgs = False, msgs + [f"seed says {claim.seed.value!r}"]
        else:
            sv = seed_value if claim.seed_formula else _seed_number(claim.seed.value)
            if sv is None:
                ok, msgs = False, msgs + [f"cannot read seed value {claim.seed.value!r}"]
            else:
                seed_err = abs(ref - sv)
                tol = (
                    claim.seed_tol
                    if claim.seed_tol is not None
                    else (1e-9 * max(1.0, abs(sv)) if claim.seed_formula else printed_tolerance(claim.seed.value))
                )
                agree = seed_err <= tol
                if claim.seed_wrong:
                    if agree:
                        ok, msgs = False, msgs + [f"seed marked wrong but agrees within {tol:.2g}"]
                    else:
                        status = SEED_WRONG
                elif not agree:
                    ok, msgs = False, msgs + [f"|value - seed| = {seed_err:.3g} > {tol:.3g}"]
    if ref is None:
        ok, msgs = False, msgs + ["claim has neither an analytic nor a numeric value"]
    if isinstance(ref, float) and not math.isfinite(ref):
        ok, msgs = False, msgs + ["non-finite value"]
    extras = {"seed_value": seed_value} if claim.seed_formula else {}
    return ClaimResult(claim, status if ok else FAIL, a, n, err, seed_err, dt, "; ".join(msgs), extras)


_CLAIM_MODULES = {
    "rimless_wheel_2d": "pdtk.claims.rimless_wheel_2d",
    "walker_2d": "pdtk.claims.walker_2d",
    "simplest_walker": "pdtk.claims.simplest_walker",
    "rolling_disk": "pdtk.claims.rolling_disk",
    "oblique_disk": "pdtk.claims.oblique_disk",
}


def claim_models() -> list[str]:
    return list(_CLAIM_MODULES)


def claims_for(model: str) -> list[Claim]:
    """All claims of ``model`` (an empty list if it has none)."""
    if model not in _CLAIM_MODULES:
        return []
    mod = importlib.import_module(_CLAIM_MODULES[model])
    out = []
    for c in mod.claims():
        out.append(c if c.model else Claim(**{**c.__dict__, "model": model, "id": f"{model}/{c.id}"}))
    ids = [c.id for c in out]
    dup = {i for i in ids if ids.count(i) > 1}
    if dup:
        raise ValueError(f"duplicate claim ids: {sorted(dup)}")
    return out
