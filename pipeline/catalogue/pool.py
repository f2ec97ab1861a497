"""Variants in a pool of worker processes on this machine (``--jobs``): their start, their bases, and
what happens when one dies or the run is stopped."""

import contextlib
import tempfile
import time
from pathlib import Path

from .variant import _lost, make_variant, rebuilt_truth


def available_cores():
    """How many processors this process may run on (its affinity, where the system has one)."""
    import os

    with contextlib.suppress(AttributeError, OSError):
        return max(1, len(os.sched_getaffinity(0)))
    return max(1, os.cpu_count() or 1)


def _run_here(todo, bases, plan, finish, thumbnails=True, **_):
    for variant in todo:
        record, files = make_variant(bases[variant.base_key], variant, plan.formats, None, thumbnails)
        finish(variant, record, files)


#: Bases of the catalogue in a worker process, read once from the file the parent wrote.
_WORKER_BASES = {}


def _init_worker(parent_pid=None, scratch=None):
    import logging
    import warnings

    if parent_pid is not None:
        die_with_parent(parent_pid)
    if scratch is not None:  # the run's own folder of temporaries (run_scratch)
        tempfile.tempdir = scratch
    # a worker shares the run's terminal: what goes wrong comes back in its record, not as
    # library warnings printed between the run's lines
    warnings.simplefilter("ignore")
    logging.getLogger().addHandler(logging.NullHandler())


def _warm_up(formats, truth):
    """Import what the variants will need, while the parent builds the bases (a worker's start)."""
    import os

    import SARWorkbench.core  # noqa: F401
    import SARWorkbench.io  # noqa: F401
    import SARWorkbench.ops.watertight  # noqa: F401
    from .. import thumbnails  # noqa: F401

    with contextlib.suppress(Exception):  # the first picture starts EGL and Mesa: not in a variant
        from SARWorkbench.core import Mesh

        tetrahedron = Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
        thumbnails.thumbnail_png(tetrahedron, size=(16, 16))
        SARWorkbench.ops.watertight.check_mesh(tetrahedron)
    if "step" in formats:
        import SARWorkbench.brep.stepfile  # noqa: F401
    if truth:  # the parent rebuilds the truth with cadquery (rebuilt_truth); workers measure
        from .. import truth as truth_module  # noqa: F401
        if "step" in formats:  # a STEP variant is read back and meshed as the truth was (OCC)
            import OCP.BRepMesh  # noqa: F401
            import OCP.STEPControl  # noqa: F401
    return os.getpid()


def _worker_bases(path):
    """The bases the parent pickled to ``path``, read once per worker process."""
    import pickle

    bases = _WORKER_BASES.get(path)
    if bases is None:
        with open(path, "rb") as stream:
            bases = pickle.load(stream)
        _WORKER_BASES.clear()
        _WORKER_BASES[path] = bases
    return bases


#: How often a worker looks whether its parent is still there, where the system cannot tell it.
PARENT_CHECK_SECONDS = 1.0


def die_with_parent(parent_pid):
    """Make this (worker) process end when its parent does, however the parent ends.

    On Linux the kernel sends SIGKILL when the parent exits (``prctl(PR_SET_PDEATHSIG)``), kill -9
    included; everywhere a daemon thread also checks the parent every second. A worker is then
    never left computing for a run nobody waits for.
    """
    import ctypes
    import os
    import signal
    import sys
    import threading

    if sys.platform.startswith("linux"):
        with contextlib.suppress(OSError, AttributeError):
            PR_SET_PDEATHSIG = 1
            ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
    if os.getppid() != parent_pid:  # the parent went before the line above took effect
        os._exit(1)

    def watch():
        while True:
            time.sleep(PARENT_CHECK_SECONDS)
            if os.getppid() != parent_pid:
                os._exit(1)

    threading.Thread(target=watch, name="sar-parent-watch", daemon=True).start()


def _run_in_worker(bases_path, variant, formats, truth, thumbnails, rebuilt=None):
    import os

    # which set this worker makes, for the parent to name should the worker be killed
    making = Path(bases_path).with_name(f"making-{os.getpid()}")
    making.write_text(variant.name, encoding="utf-8")
    try:
        return make_variant(_worker_bases(bases_path)[variant.base_key], variant, formats, truth, thumbnails,
                            rebuilt)
    finally:
        making.unlink()


class WorkerLost(RuntimeError):
    """A worker process of a ``jobs`` run ended abruptly (killed, or out of memory): the run
    stops, the variants made are kept; the message is one line (exit code 1)."""


def _worker_lost(processes, folder, num_made, num_todo):
    """The one-line message of a pool whose worker ended abruptly: which of its ``processes``
    (multiprocessing.Process), how, the set it was making, and what to do."""
    import signal
    import time

    def exitcode(process):
        with contextlib.suppress(ValueError):  # closed
            return process.exitcode

    # the pool saw a worker's pipe close: its exit may come a moment later, and the pool's own
    # thread may be reaping it as we ask (then we see None until that thread has noted it)
    deadline = time.monotonic() + 2
    while any(exitcode(p) is None for p in processes) and time.monotonic() < deadline:
        time.sleep(0.02)
    dead = [p for p in processes if exitcode(p) not in (None, 0)]
    # the pool ends the others with SIGTERM once one has gone: name one that went otherwise first
    dead.sort(key=lambda p: exitcode(p) == -signal.SIGTERM)
    what = "a worker process ended abruptly"
    if dead:
        process = dead[0]
        what = f"worker process {process.pid} ended abruptly"
        code = exitcode(process)
        if code < 0:
            with contextlib.suppress(ValueError):
                what += f" (killed by {signal.Signals(-code).name})"
        else:
            what += f" (exit code {code})"
        with contextlib.suppress(OSError):
            what += f" while making set {(Path(folder) / f'making-{process.pid}').read_text(encoding='utf-8')!r}"
    return (f"{what}; {num_made} of {num_todo} variant(s) were made and are kept: run again to make the "
            "rest (with fewer --jobs if the machine ran out of memory)")


#: The environment of worker processes, where the user set none: one job per core, so one thread
#: each for the libraries that would start a thread per core in every worker (numpy's BLAS,
#: OpenMP, Mesa's rasteriser for the thumbnails) and whose threads then wait spinning for cores
#: the other workers hold. Dask's nanny sets the same for its workers.
WORKER_ENVIRONMENT = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
                      "LP_NUM_THREADS": "1"}


def _start_pool(jobs, plan):
    """Worker processes, started and importing what they need before the bases exist (so their
    start-up runs while the parent builds and analyses the bases)."""
    import multiprocessing
    import os
    from concurrent.futures import ProcessPoolExecutor

    # spawn: OpenCASCADE, VTK and FreeCAD do not survive a fork of a process that loaded them
    context = multiprocessing.get_context("spawn")
    _quiet_resource_tracker()
    pool = ProcessPoolExecutor(max_workers=jobs, mp_context=context, initializer=_init_worker,
                               initargs=(os.getpid(), tempfile.tempdir))
    truth = any(v.truth for v in plan.variants)
    saved = {name: os.environ.get(name) for name in WORKER_ENVIRONMENT}
    # Ctrl-C reaches every process of the terminal: the workers take SIGINT blocked from their
    # first instruction (a blocked signal stays blocked across exec) and are ended by this one,
    # which gets the signal when it unblocks it below (it is held, not lost)
    blocked = _block_interrupts()
    try:
        # a spawned worker takes this process' environment when it starts, below
        os.environ.update({k: v for k, v in WORKER_ENVIRONMENT.items() if saved[k] is None})
        for _ in range(jobs):  # one task each: every worker starts now, not at the first variant
            pool.submit(_warm_up, plan.formats, truth)
    except BaseException:
        _stop_workers(pool)
        raise
    finally:
        for name, value in saved.items():
            if value is None:
                os.environ.pop(name, None)
        _unblock_interrupts(blocked)
    return pool


#: The warnings filter the semaphore tracker of the workers' queues starts with (it takes this
#: process' -W options): a run ended by Ctrl-C or SIGTERM leaves the queues' semaphores to it,
#: which it frees, saying so in two lines of warnings on the user's terminal.
TRACKER_WARNINGS = "ignore::UserWarning:multiprocessing.resource_tracker"


def _quiet_resource_tracker():
    import sys

    if TRACKER_WARNINGS not in sys.warnoptions:  # read when the tracker starts, with the first queue
        sys.warnoptions.append(TRACKER_WARNINGS)


def _block_interrupts():
    import signal

    with contextlib.suppress(AttributeError, ValueError, OSError):  # no such call here, or not the main thread
        return signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    return None


def _unblock_interrupts(previous):
    import signal

    if previous is not None and signal.SIGINT not in previous:
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})


def _run_pool(todo, bases, plan, finish, pool=None, thumbnails=True, **_):
    import pickle
    from concurrent.futures import as_completed
    from concurrent.futures.process import BrokenProcessPool

    try:
        with tempfile.TemporaryDirectory(prefix="sar-bases-") as folder:
            # the bases go to each worker once, as one file it reads (not with every variant)
            path = str(Path(folder) / "bases.pickle")
            with open(path, "wb") as stream:
                pickle.dump(bases, stream, protocol=pickle.HIGHEST_PROTOCOL)
            futures = {pool.submit(_run_in_worker, path, v, plan.formats, None, thumbnails): v
                       for v in todo if not v.truth}
            # the truth-checked variants once this process, idle otherwise, has rebuilt their truth
            for v in [v for v in todo if v.truth]:
                rebuilt = rebuilt_truth(bases[v.base_key], v)
                futures[pool.submit(_run_in_worker, path, v, plan.formats, None, thumbnails, rebuilt)] = v
            # the pool forgets its processes once one has died: keep them to name it
            processes, num_made = list((getattr(pool, "_processes", None) or {}).values()), 0
            try:
                for future in as_completed(futures):
                    variant = futures[future]
                    try:
                        record, files = future.result()
                    except BrokenProcessPool:
                        raise
                    except Exception as error:  # its result did not come back: report the variant, go on
                        record, files = _lost(variant, error), {}
                    finish(variant, record, files)
                    num_made += 1
            except BrokenProcessPool:  # a worker was killed: the pool's other work is lost with it
                raise WorkerLost(_worker_lost(processes, folder, num_made, len(todo))) from None
    except BaseException:  # interrupted or terminated: stop the workers now, not after their work
        _stop_workers(pool)
        raise
    pool.shutdown(wait=True)


def _stop_workers(pool):
    # ProcessPoolExecutor has no public way to end its workers before Python 3.14's
    # terminate_workers(); its process table is the one place that lists them
    processes = getattr(pool, "_processes", None) or {}
    for process in list(processes.values()):
        with contextlib.suppress(Exception):
            process.kill()
    pool.shutdown(wait=False, cancel_futures=True)
