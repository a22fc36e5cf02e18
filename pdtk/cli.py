"""``pdtk``: the command-line entry point.

Every subcommand prints a human table by default and JSON with ``--json`` where it reports data.
Exit status: 0 success, 1 a failed claim or a ``--check`` difference, 2 bad input (one line on
stderr naming the problem, never a traceback).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Sequence

from pdtk.errors import PdtkError


def _models_arg(value: str | None) -> list[str]:
    from pdtk.models import get_model, model_names

    if value is None:
        return model_names()
    get_model(value)  # raises UnknownModelError with the list of known models
    return [value]


def _emit_json(obj) -> None:
    json.dump(obj, sys.stdout, indent=2, default=_json_default)
    sys.stdout.write("\n")


def _json_default(o):
    import numpy as np

    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, complex):
        return {"re": o.real, "im": o.imag}
    return str(o)


def _table(rows: list[list[str]], header: list[str]) -> str:
    widths = [max(len(str(r[i])) for r in [header, *rows]) for i in range(len(header))]
    line = "  ".join(h.ljust(w) for h, w in zip(header, widths))
    out = [line, "  ".join("-" * w for w in widths)]
    out += ["  ".join(str(c).ljust(w) for c, w in zip(r, widths)) for r in rows]
    return "\n".join(out)


def _fmt(v, width: int = 20) -> str:
    if v is None:
        return "-"
    if isinstance(v, str):
        return v if len(v) <= width else v[: width - 3] + "..."
    if v == 0:
        return "0"
    return f"{v:.10g}" if 1e-4 <= abs(v) < 1e6 else f"{v:.6e}"


# -- commands -----------------------------------------------------------------------------------
def cmd_list(args) -> int:
    from pdtk.models import get_model, model_names

    models = [get_model(n) for n in model_names()]
    if args.json:
        _emit_json(
            [
                {
                    "name": m.name,
                    "title": m.title,
                    "source": m.source,
                    "parameters": [
                        {
                            "name": p.name,
                            "symbol": str(p.symbol),
                            "seed_notation": p.seed_notation,
                            "meaning": p.meaning,
                            "default": p.default,
                            "range": p.domain.describe(),
                        }
                        for p in m.params
                    ],
                }
                for m in models
            ]
        )
        return 0
    for m in models:
        print(f"{m.name}: {m.title} ({m.source})")
        for p in m.params:
            print(
                f"    --param {p.name}=...  {p.meaning} [{p.seed_notation or p.symbol}]; {p.domain.describe()}; "
                f"default {p.default:g}"
            )
    return 0


def cmd_derive(args) -> int:
    from pdtk.describe import describe
    from pdtk.models import get_model

    model = get_model(args.model)
    info = describe(model, latex=args.latex)
    if args.json:
        _emit_json(info)
    else:
        print(info["text"])
    return 0


def cmd_regenerate(args) -> int:
    from pathlib import Path

    from pdtk.codegen.regenerate import generated_root, regenerate

    root = Path(args.dir) if args.dir else generated_root()
    reports = regenerate(_models_arg(args.model), root, args.check, progress=lambda m: print(m, file=sys.stderr))
    bad = False
    for r in reports:
        if args.check:
            if r.changed:
                bad = True
                print(f"{r.model}: generated code differs from the derivation ({r.seconds:.1f} s):")
                for f in r.changed:
                    print(f"    {f}")
            else:
                print(f"{r.model}: up to date ({r.seconds:.1f} s)")
        else:
            print(f"{r.model}: {len(r.written)} file(s) written ({r.seconds:.1f} s)")
    if bad:
        print("run `pdtk regenerate` and commit the result", file=sys.stderr)
    return 1 if bad else 0


def cmd_codegen(args) -> int:
    from pathlib import Path

    from pdtk.atomic import write_text
    from pdtk.codegen import render_files
    from pdtk.models import get_model

    model = get_model(args.model)
    files = render_files(model)
    wanted = {"c": (f"{model.name}.h", f"{model.name}.c"), "numpy": (f"{model.name}_np.py",)}[args.lang]
    out = Path(args.out)
    for name in wanted:
        write_text(out / name, files[name])
        print(out / name)
    return 0


def cmd_verify(args) -> int:
    from pdtk.claims import PASS, SEED_WRONG, claim_models, claims_for, evaluate

    models = [args.model] if args.model else claim_models()
    if args.model:
        _models_arg(args.model)
    selected = []
    for m in models:
        for c in claims_for(m):
            if args.claim and args.claim not in c.id:
                continue
            if args.skip_slow and c.slow:
                continue
            selected.append(c)
    results = []
    t0 = time.perf_counter()
    for i, c in enumerate(selected, 1):
        if sys.stderr.isatty() and not args.json:
            print(f"\r[{i}/{len(selected)}] {c.id[:70]:70s}", end="", file=sys.stderr, flush=True)
        results.append(evaluate(c))
    if sys.stderr.isatty() and not args.json:
        print("\r" + " " * 80 + "\r", end="", file=sys.stderr)
    failed = [r for r in results if r.status not in (PASS, SEED_WRONG)]
    if args.json:
        _emit_json(
            {
                "claims": [r.as_dict() for r in results],
                "passed": len(results) - len(failed),
                "failed": len(failed),
                "seconds": round(time.perf_counter() - t0, 2),
            }
        )
    else:
        rows = []
        for r in results:
            seed = (
                "-"
                if r.claim.seed is None
                else f"{_fmt(r.extras.get('seed_value', r.claim.seed.value))} ({r.claim.seed.place})"
            )
            rows.append(
                [r.claim.id, r.claim.title[:60], seed[:48], _fmt(r.analytic), _fmt(r.numeric), _fmt(r.error), r.status]
            )
        print(_table(rows, ["claim", "statement", "seed (place)", "closed form", "numeric", "error", "status"]))
        n_wrong = sum(r.status == SEED_WRONG for r in results)
        print(
            f"\n{len(results)} claims: {len(results) - len(failed)} pass ({n_wrong} of them confirm a seed error), "
            f"{len(failed)} fail; {time.perf_counter() - t0:.1f} s"
        )
        for r in failed:
            print(f"FAIL {r.claim.id}: {r.message}")
    return 1 if failed else 0


def cmd_limit_cycle(args) -> int:
    from pdtk.analysis import fixed_points
    from pdtk.models import get_model
    from pdtk.numerics.system import NumericSystem

    model = get_model(args.model)
    params = model.params.resolve(args.param or [])
    system = NumericSystem.of(model)
    reports = fixed_points(model, params, system)
    if args.json:
        _emit_json({"model": model.name, "params": dict(params), "fixed_points": [r.as_dict(system) for r in reports]})
        return 0
    print(f"{model.name} at " + ", ".join(f"{k}={v:g}" for k, v in params.items()))
    if not reports:
        print("no fixed point predicted at these parameters")
    for r in reports:
        d = r.as_dict(system)
        if not r.found:
            print(f"  {r.label}: {r.message}")
            continue
        state = ", ".join(f"{k}={v:.12g}" for k, v in d["state"].items())
        sec = ", ".join(f"{k}={v:.12g}" for k, v in d["section"].items())
        mults = ", ".join(f"{m['re']:.10g}" + (f"{m['im']:+.10g}i" if m["im"] else "") for m in d["multipliers"])
        period = "undefined (at rest)" if r.period is None else f"{r.period:.12g}"
        print(f"  {r.label} ({r.note}): {'stable' if r.stable else 'unstable'}")
        print(f"      section {sec}; state {state}")
        print(f"      period {period}; multipliers {mults}")
        if r.expected:
            print(f"      closed form: {r.expected}")
    return 0


def cmd_figure(args) -> int:
    from pdtk.figures import FIGURES, make_figure

    if args.list or not args.name:
        for name, fig in FIGURES.items():
            print(f"{name}: {fig.title}")
        return 0
    path = make_figure(args.name, fmt=args.format, out=args.out, quick=args.quick)
    print(path)
    return 0


def cmd_bench(args) -> int:
    from pdtk.benchmarks import run_benchmarks

    results = run_benchmarks(quick=args.quick, only=args.only)
    if args.json:
        _emit_json(results)
    else:
        for r in results:
            verdict = "SKIPPED" if r.get("skipped") else ("met" if r["target_met"] else "NOT met")
            print(f"{r['name']}: {r['summary']}  [{verdict}: {r['target']}]")
    return 0 if all(r["target_met"] or r.get("skipped") for r in results) else 1


def build_parser() -> argparse.ArgumentParser:
    from pdtk import __version__

    parser = argparse.ArgumentParser(prog="pdtk", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"pdtk {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    p = sub.add_parser("list", help="models and their parameters")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_list)

    p = sub.add_parser("derive", help="derive a model's equations and print them with its closed forms")
    p.add_argument("model")
    p.add_argument("--json", action="store_true")
    p.add_argument("--latex", action="store_true", help="LaTeX instead of plain text for expressions")
    p.set_defaults(func=cmd_derive)

    p = sub.add_parser("regenerate", help="rewrite generated/ from the derivations (or --check it)")
    p.add_argument("model", nargs="?")
    p.add_argument("--check", action="store_true", help="only compare; exit 1 if anything differs")
    p.add_argument("--dir", help="generated/ folder (default: the checkout's, else the installed one)")
    p.set_defaults(func=cmd_regenerate)

    p = sub.add_parser("codegen", help="write one model's generated C or numpy code into a folder")
    p.add_argument("model")
    p.add_argument("--lang", choices=["c", "numpy"], required=True)
    p.add_argument("--out", required=True)
    p.set_defaults(func=cmd_codegen)

    p = sub.add_parser("verify", help="the claim table: closed form vs numerics vs seed (exit 1 on failure)")
    p.add_argument("model", nargs="?")
    p.add_argument("--json", action="store_true")
    p.add_argument("--claim", help="only claims whose id contains this text")
    p.add_argument("--skip-slow", action="store_true", help="leave out claims marked slow")
    p.set_defaults(func=cmd_verify)

    p = sub.add_parser("limit-cycle", help="fixed points of the return map: state, period, multipliers")
    p.add_argument("model")
    p.add_argument("--param", action="append", metavar="NAME=VALUE", help="model parameter (repeatable)")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_limit_cycle)

    p = sub.add_parser("figure", help="reproduce a seed figure (PNG by default)")
    p.add_argument("name", nargs="?")
    p.add_argument("--format", choices=["png", "pdf"], default="png")
    p.add_argument("--out", help="output file, or a folder for NAME.FORMAT in it (default: NAME.FORMAT here)")
    p.add_argument("--list", action="store_true", help="list the figures")
    p.add_argument("--quick", action="store_true", help="coarser grids (for tests)")
    p.set_defaults(func=cmd_figure)

    p = sub.add_parser("bench", help="performance benchmarks, reported as ratios measured in one run")
    p.add_argument("--json", action="store_true")
    p.add_argument("--quick", action="store_true", help="smaller problem sizes")
    p.add_argument("--only", help="only benchmarks whose name contains this text")
    p.set_defaults(func=cmd_bench)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return args.func(args)
    except PdtkError as exc:
        for line in str(exc).splitlines():
            print(f"pdtk: error: {line}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("pdtk: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
