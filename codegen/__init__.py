"""Code generation: C99, numpy and in-memory (LLVM) simulators from one hybrid-system description.

``compile(model, backend)`` gives the same public surface for every backend: ``rhs``, ``flow``,
``return_map`` and ``section_map`` (plus guards and resets by name). ``render_files(model)`` gives
the text of the committed files under ``generated/<model>/``.
"""

from __future__ import annotations

from pdtk.derivations.hybrid import Model

BACKENDS = ("numpy", "c", "llvm")


def _model(model: str | Model) -> Model:
    if isinstance(model, str):
        from pdtk.models import get_model

        return get_model(model)
    return model


def render_files(model: str | Model) -> dict[str, str]:
    """File name -> text of the generated C header/source and numpy module of ``model``."""
    from pdtk.codegen import c99, numpy_backend

    m = _model(model)
    system = m.derive()
    header, source = c99.render(system)
    init = (
        f'"""Generated simulators of model `{m.name}` ({m.title}; {m.source}).\n\n'
        f"Files: {m.name}.h / {m.name}.c (C99) and {m.name}_np.py (numpy). Do not edit: run\n"
        '`pdtk regenerate`.\n"""\n'
    )
    return {
        "__init__.py": init,
        f"{m.name}.h": header,
        f"{m.name}.c": source,
        f"{m.name}_np.py": numpy_backend.render(system),
    }


def compile(model, backend: str = "numpy"):  # noqa: A001 - the design's name
    """An in-process simulator of ``model`` (a name, a Model or a HybridSystem).

    ``backend`` is one of ``numpy``, ``c``, ``llvm``.
    """
    from pdtk.derivations.hybrid import HybridSystem

    if backend not in BACKENDS:
        raise ValueError(f"`backend` must be one of {', '.join(BACKENDS)}; got {backend!r}")
    system = model if isinstance(model, HybridSystem) else _model(model).derive()
    if backend == "numpy":
        from pdtk.codegen import numpy_backend

        return numpy_backend.load(system)
    if backend == "llvm":
        from pdtk.codegen import llvm

        return llvm.load(system)
    from pdtk.codegen import c99
    from pdtk.codegen.cbuild import CLibrary, build

    header, source = c99.render(system)
    path = build(system.name, header, source)
    ns = len(system.section.coords) if system.section is not None else 0
    guards = [g.name for g in system.guards]
    return CLibrary(path, system.name, system.nx, len(system.params), guards, ns, len(system.outputs))


def fastest(model):
    """The C backend when a compiler is available, else the numpy module (same call surface)."""
    from pdtk.errors import PdtkError

    try:
        return compile(model, "c")
    except PdtkError:
        return compile(model, "numpy")
