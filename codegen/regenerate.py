"""Write (or check) the committed generated code under ``generated/<model>/``.

Output is deterministic, so ``check`` is a byte comparison of fresh renders with what is on disk.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

from pdtk.atomic import write_text
from pdtk.codegen import render_files


def generated_root() -> Path:
    """``generated/`` of the source checkout containing the working directory, else the installed copy."""
    here = Path.cwd().resolve()
    for d in (here, *here.parents):
        pp = d / "pyproject.toml"
        if pp.is_file() and 'name = "pdtk"' in pp.read_text(encoding="utf-8", errors="replace"):
            return d / "generated"
    import pdtk.generated

    return Path(pdtk.generated.__file__).parent


@dataclass
class ModelReport:
    model: str
    seconds: float
    changed: list[str]
    written: list[str]


def regenerate(
    models: Iterable[str], root: Path, check: bool, progress: Callable[[str], None] | None = None
) -> list[ModelReport]:
    """Render every model; with ``check`` only compare, else write files that differ (atomically)."""
    reports = []
    for name in models:
        if progress:
            progress(f"{'checking' if check else 'regenerating'} {name} ...")
        t0 = time.perf_counter()
        files = render_files(name)
        changed, written = [], []
        for fname, text in files.items():
            path = root / name / fname
            old = path.read_text(encoding="utf-8") if path.is_file() else None
            if old != text:
                changed.append(str(path))
                if not check:
                    write_text(path, text)
                    written.append(str(path))
        reports.append(ModelReport(name, time.perf_counter() - t0, changed, written))
    return reports
