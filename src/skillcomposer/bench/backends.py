"""Where the benchmark's sequences run: in this process, in a local process pool, or as Ray tasks.

Every backend runs each (variant, scene, run) sequence through the same function (runner.run_sequence, via
`sequence_task`), so episodes, traces, library snapshots and resume records are the same whichever runs them.
A backend is chosen by a typed BackendConfig (from `bench --backend/--jobs/--ray-address`) and `make_backend`.

Ray (the optional `cluster` extra): without an address it starts a local instance with `jobs` CPUs; with one it
joins that cluster. Workers write to --out themselves, as the pool's do, so on a cluster --out must be a
directory every node sees at the same path (a shared filesystem), and skillcomposer must be installed on the
nodes; a task that cannot see --out fails with a message saying so, before it runs anything.
"""

from __future__ import annotations

import queue as queue_mod
import signal
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from multiprocessing import get_context
from pathlib import Path
from typing import Any, Protocol

BACKENDS = ("pool", "ray")
Todo = list[tuple[Any, set[int]]]  # (SequenceSpec, prompt ids already recorded)
_MARK = ".bench-out-here"  # the driver writes it in --out; a Ray task that cannot read it is on another disk


@dataclass(frozen=True)
class BackendConfig:
    kind: str = "pool"  # pool: local worker processes (one job: this process); ray: Ray tasks
    jobs: int = 1  # pool: worker processes; ray without an address: the local instance's CPUs
    ray_address: str | None = None  # ray: an existing cluster ("auto", "ray://host:10001", "host:6379")
    ray_init: dict[str, Any] = field(default_factory=dict)  # extra ray.init() arguments (tests: log_to_driver)

    def __post_init__(self) -> None:
        if self.kind not in BACKENDS:
            raise ValueError(f"unknown bench backend {self.kind!r}; choose from {', '.join(BACKENDS)}")
        if self.jobs < 1:
            raise ValueError("--jobs must be at least 1")
        if self.ray_address is not None and self.kind != "ray":
            raise ValueError("--ray-address needs --backend ray")


class Backend(Protocol):
    def run(self, plan, todo: Todo, on_episode: Callable[[dict], None] | None, factory) -> int:
        """Run every sequence in `todo`; returns how many episodes were recorded."""


def make_backend(config: BackendConfig) -> Backend:
    if config.kind == "ray":
        return RayBackend(config)
    return PoolBackend(config.jobs)


def sequence_task(plan, spec, done: set[int], queue, factory) -> int:
    """One sequence, as every backend runs it; `queue` (or None) takes the per-episode progress messages."""
    from .runner import run_sequence

    return run_sequence(plan, spec, done, report=queue.put if queue is not None else None, factory=factory)


# ------------------------------------------------------------------------------------------ process pool


class PoolBackend:
    def __init__(self, jobs: int):
        self.jobs = jobs

    def run(self, plan, todo: Todo, on_episode, factory) -> int:
        if self.jobs <= 1 or len(todo) <= 1:
            return sum(sequence_task(plan, spec, have, _Callback(on_episode), factory) for spec, have in todo)
        # `factory` goes to the workers by pickle: a module-level function or a picklable object.
        ctx = get_context("spawn")  # no fork: the parent has threads (the progress bar), MuJoCo/EGL state
        with ctx.Manager() as manager:
            queue = manager.Queue()
            pool = ctx.Pool(processes=min(self.jobs, len(todo)), initializer=_worker_init)
            try:
                pending = [pool.apply_async(sequence_task, (plan, spec, have, queue, factory))
                           for spec, have in todo]
                recorded = _collect(pending, lambda r: r.ready(), lambda r: r.get(), queue, on_episode)
                pool.close()
            except BaseException:
                # Interrupted (Ctrl-C, SIGTERM) or a sequence failed: stop the other workers too; every episode
                # they finished is on disk, so --resume continues from there.
                pool.terminate()
                raise
            finally:
                pool.join()
        return recorded


class _Callback:
    """A queue-like front for the in-process case: put() reports at once."""

    def __init__(self, fn):
        self.put = fn if fn is not None else (lambda msg: None)


def _worker_init() -> None:
    # Ctrl-C is the parent's to handle: it terminates the workers, so they do not print tracebacks of their own.
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _collect(pending: list, ready, get, queue, on_episode) -> int:
    """Wait for every pending result, passing progress messages on; a task's exception is raised here."""
    recorded = 0
    while pending:
        time.sleep(0.2)
        _drain(queue, on_episode)
        still = []
        for r in pending:
            if ready(r):
                recorded += get(r)
            else:
                still.append(r)
        pending = still
    _drain(queue, on_episode)
    return recorded


def _drain(queue, on_episode) -> None:
    while True:
        try:
            msg = queue.get_nowait()
        except queue_mod.Empty:  # ray.util.queue.Empty is a subclass
            return
        if on_episode is not None:
            on_episode(msg)


# ------------------------------------------------------------------------------------------ Ray


class RayBackend:
    def __init__(self, config: BackendConfig):
        self.config = config

    def run(self, plan, todo: Todo, on_episode, factory) -> int:
        if not todo:
            return 0
        ray = _import_ray()
        from ray.util.queue import Queue

        kwargs: dict[str, Any] = {"include_dashboard": False, **self.config.ray_init}
        if self.config.ray_address is None:
            kwargs.setdefault("num_cpus", self.config.jobs)
        else:
            kwargs["address"] = self.config.ray_address
        started = not ray.is_initialized()
        if started:
            ray.init(**kwargs)
        mark = Path(plan.out) / _MARK
        mark.write_text(str(Path(plan.out).resolve()), encoding="utf-8")
        refs: list = []
        queue = None
        try:
            queue = Queue()
            task = ray.remote(num_cpus=1, max_retries=0)(_ray_sequence)
            refs = [task.remote(plan, spec, have, queue, factory) for spec, have in todo]
            return _collect(list(refs), lambda r: bool(ray.wait([r], timeout=0)[0]), ray.get, queue, on_episode)
        except BaseException:
            for r in refs:  # as the pool terminates: episodes finished are on disk, --resume continues
                ray.cancel(r, force=True)
            raise
        finally:
            mark.unlink(missing_ok=True)
            if started:
                ray.shutdown()
            elif queue is not None:  # an instance we joined keeps running: leave no actor of ours in it
                queue.shutdown(force=True)


def _ray_sequence(plan, spec, done: set[int], queue, factory) -> int:
    if not (Path(plan.out) / _MARK).exists():
        raise RuntimeError(f"this Ray node cannot see --out {plan.out} (no {_MARK} there): on a cluster, --out "
                           "must be on a filesystem every node mounts at the same path")
    return sequence_task(plan, spec, done, queue, factory)


def _import_ray():
    try:
        import ray
    except ImportError:
        raise RuntimeError("--backend ray needs Ray: pip install 'skillcomposer[cluster]' (or ray)") from None
    return ray
