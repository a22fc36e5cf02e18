"""One executor interface for sweeps: a local process pool, or Dask when a scheduler is given.

Results stream to a folder as they arrive (one file per task, written atomically), so an
interrupted sweep resumes where it stopped: tasks whose result file exists are not run again.
"""

from __future__ import annotations

import hashlib
import json
import os
import pickle
from collections.abc import Callable, Hashable, Iterable
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

from pdtk.atomic import write_with
from pdtk.errors import PdtkError


class ResultStore:
    """A folder of task results, keyed by a stable hash of the task key."""

    def __init__(self, folder: str | os.PathLike):
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)

    def _path(self, key: Hashable) -> Path:
        digest = hashlib.sha256(json.dumps(key, sort_keys=True, default=str).encode()).hexdigest()[:20]
        return self.folder / f"{digest}.pkl"

    def has(self, key: Hashable) -> bool:
        return self._path(key).is_file()

    def load(self, key: Hashable):
        with open(self._path(key), "rb") as fh:
            return pickle.load(fh)

    def save(self, key: Hashable, value) -> None:
        def write(tmp: Path) -> None:
            with open(tmp, "wb") as fh:
                pickle.dump(value, fh, protocol=pickle.HIGHEST_PROTOCOL)

        write_with(self._path(key), write)


def default_workers() -> int:
    return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1))


def run_tasks(
    fn: Callable,
    tasks: Iterable[tuple[Hashable, tuple]],
    *,
    store: ResultStore | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> dict:
    """Run ``fn(*args)`` for each ``(key, args)``; return ``{key: result}``.

    ``fn`` must be importable (a module-level function) so worker processes can run it. With
    ``scheduler`` (a Dask address such as ``tcp://host:8786``) the tasks go to that cluster;
    otherwise to a local pool of ``workers`` processes (1 runs in this process).
    """
    tasks = list(tasks)
    results: dict = {}
    todo = []
    for key, args in tasks:
        if store is not None and store.has(key):
            results[key] = store.load(key)
        else:
            todo.append((key, args))
    total, done = len(tasks), len(results)
    if progress:
        progress(done, total)

    def finish(key, value):
        nonlocal done
        results[key] = value
        if store is not None:
            store.save(key, value)
        done += 1
        if progress:
            progress(done, total)

    if not todo:
        return results
    if scheduler:
        try:
            from dask.distributed import Client
            from dask.distributed import as_completed as dask_completed
        except ImportError:
            raise PdtkError(
                "a Dask scheduler was given but dask[distributed] is not installed (pip install 'dask[distributed]')"
            ) from None
        with Client(scheduler) as client:
            futures = {client.submit(fn, *args, pure=False): key for key, args in todo}
            for fut in dask_completed(futures):
                finish(futures[fut], fut.result())
        return results
    workers = workers or default_workers()
    if workers == 1 or len(todo) == 1:
        for key, args in todo:
            finish(key, fn(*args))
        return results
    with ProcessPoolExecutor(max_workers=min(workers, len(todo))) as pool:
        futures = {pool.submit(fn, *args): key for key, args in todo}
        for fut in as_completed(futures):
            finish(futures[fut], fut.result())
    return results
