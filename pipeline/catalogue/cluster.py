"""Variants on a Dask cluster (``--scheduler``): connecting, warming the workers up, and a lost scheduler."""

import contextlib
import time
import typing

from .bases import _digest
from .pool import _warm_up
from .variant import _lost, make_variant, rebuilt_truth


#: How long to try reaching a Dask scheduler before saying it cannot be reached (seconds).
DASK_CONNECT_SECONDS = 10


#: How long a variant whose result did not come back waits to see whether the scheduler is
#: gone (seconds).
DASK_LOST_SECONDS = 3


#: How long the variants wait for the Dask workers' warm-up at the most (seconds).
DASK_WARM_UP_SECONDS = 120


#: Times the scheduler runs a variant again after it raised (beyond the reruns it does by itself
#: for a worker lost while running it).
DASK_RETRIES = 2


class SchedulerError(RuntimeError):
    """The Dask scheduler cannot be reached (``unreachable``: a bad address, exit code 2) or went
    away during the run (exit code 1); the message is one line."""

    def __init__(self, message, unreachable=False):
        super().__init__(message)
        self.unreachable = unreachable


@contextlib.contextmanager
def _dask_quiet():
    """distributed logs connection trouble to stderr itself (tracebacks included); the run reports
    what matters in one line instead, so its loggers stay quiet while it runs."""
    import logging

    loggers = [logging.getLogger(name) for name in ("distributed", "tornado", "asyncio")]
    levels = [logger.level for logger in loggers]
    for logger in loggers:
        logger.setLevel(logging.CRITICAL + 1)
    try:
        yield
    finally:
        for logger, level in zip(loggers, levels):
            logger.setLevel(level)


def _dask_client(scheduler):
    from distributed import Client

    class RunClient(Client):
        # a client whose start failed would close itself when collected, at exit: 20 s of waiting
        # for an answer that will not come, then a traceback; ours are closed by the run instead
        def __del__(self):
            pass

    try:
        return RunClient(scheduler, set_as_default=False, timeout=DASK_CONNECT_SECONDS)
    except (OSError, TimeoutError, ValueError, TypeError) as error:
        reason = " ".join(str(error).split()) or type(error).__name__
        raise SchedulerError(f"cannot reach the Dask scheduler at {scheduler}: {reason}",
                             unreachable=True) from None
    except Exception as error:  # what answers there speaks another protocol (a proxy, a web server)
        raise SchedulerError(f"cannot reach the Dask scheduler at {scheduler}: what answers there is "
                             f"not a Dask scheduler ({type(error).__name__})", unreachable=True) from None


def _probe(scheduler):
    """Fail at once on a TCP address nothing listens at (distributed would retry until its
    timeout, then say only that it timed out)."""
    import socket
    from urllib.parse import urlsplit

    try:
        parts = urlsplit(str(scheduler) if "://" in str(scheduler) else f"tcp://{scheduler}")
        host, port = parts.hostname, parts.port
    except ValueError as error:
        raise SchedulerError(f"not a scheduler address: {scheduler} ({error})", unreachable=True) from None
    if parts.scheme != "tcp" or not host or port is None:
        return  # tls://, ucx://, inproc://: distributed knows how to reach those
    try:
        socket.create_connection((host, port), timeout=DASK_CONNECT_SECONDS).close()
    except OSError as error:
        reason = error.strerror or type(error).__name__
        if isinstance(error, TimeoutError):
            reason = f"no answer within {DASK_CONNECT_SECONDS} s"
        raise SchedulerError(f"cannot reach the Dask scheduler at {scheduler}: {reason}",
                             unreachable=True) from None


def _base_on_worker(base):
    return base


def _start_dask(stack, scheduler, plan):
    """A :class:`DaskRun` on the cluster at ``scheduler`` (:func:`_probe` has found it
    listening), closed with ``stack`` (a contextlib.ExitStack). Its workers start importing what
    the variants need now, while this process builds the bases (as ``--jobs`` workers do)."""
    stack.enter_context(_dask_quiet())
    client = stack.enter_context(_dask_client(scheduler))
    truth = any(v.truth for v in plan.variants)
    try:
        workers = list(client.scheduler_info().get("workers", {}))
    except Exception:  # no warm-up is no loss: the variants import what they need
        workers = []
    # allowed elsewhere: a warm-up whose worker is lost runs on another instead of waiting forever
    warm_ups = [client.submit(_warm_up, plan.formats, truth, workers=[w], allow_other_workers=True, pure=False)
                for w in workers]
    return DaskRun(client, scheduler, warm_ups)


class DaskRun(typing.NamedTuple):
    """A catalogue's Dask client, the scheduler's address as the user gave it, and the warm-up
    tasks sent to its workers (kept: a future let go of is a task cancelled)."""

    client: object
    address: str
    warm_ups: list


def _run_dask(todo, bases, plan, finish, dask=None, thumbnails=True, **_):
    """Variants on a Dask cluster, through ``dask`` (:func:`_start_dask`)."""
    from concurrent.futures import CancelledError

    from distributed import as_completed

    client, scheduler = dask.client, dask.address
    # a worker unpickles a task's arguments (our classes) in its event loop while its warm-up may
    # still be importing their modules in its task thread: the two imports race (KeyError in
    # importlib, the worker ends). So nothing of ours is sent before the warm-ups are done (one
    # that failed is no loss); the variants could not start any sooner
    deadline = time.monotonic() + DASK_WARM_UP_SECONDS
    for warm_up in dask.warm_ups:
        with contextlib.suppress(Exception):
            warm_up.result(timeout=max(0.0, deadline - time.monotonic()))
    # each base is a task whose spec holds it, not scattered data: when every worker holding
    # it is lost the scheduler runs that task again on a live worker, so work survives churn
    shipped = {}
    for key, base in bases.items():
        tag = _digest({"source": plan.source_digest, "base": key, "analysis": plan.analysis_options,
                       "parts": plan.parts, "step": "step" in plan.formats})[:24]
        shipped[key] = client.submit(_base_on_worker, base, key=f"sar-base-{tag}", pure=False)
    futures = {}
    # the truth-checked variants last, once this process has rebuilt their truth (cadquery
    # here, not on every worker)
    for variant in sorted(todo, key=lambda v: v.truth):
        rebuilt = rebuilt_truth(bases[variant.base_key], variant) if variant.truth else None
        future = client.submit(make_variant, shipped[variant.base_key], variant, plan.formats,
                               None, thumbnails, rebuilt, pure=False, retries=DASK_RETRIES,
                               key=f"sar-variant-{variant.digest[:24]}")
        futures[future] = variant
    made = 0
    for future in as_completed(futures, loop=client.loop):
        variant = futures[future]
        try:
            record, files = future.result()
        except (CancelledError, OSError) as error:
            if _scheduler_lost(client, scheduler, error):
                raise SchedulerError(f"lost the Dask scheduler at {scheduler} after {made} of "
                                     f"{len(todo)} variant(s) (those are kept: run again to "
                                     "make the rest)") from None
            record, files = _lost(variant, error), {}
        except Exception as error:
            record, files = _lost(variant, error), {}
        finish(variant, record, files)
        made += 1


def _scheduler_lost(client, scheduler, error):
    """Whether a variant's result did not come back because the scheduler is gone, not its worker:
    the client may not have noticed yet (its result fetch from the scheduler failed first), and
    a scheduler going down may still accept connections for a moment: both are asked for up to
    :data:`DASK_LOST_SECONDS`."""
    if "connection-lost" in str(error):
        return True
    deadline = time.monotonic() + DASK_LOST_SECONDS
    while True:
        if client.status != "running":
            return True
        try:
            _probe(scheduler)
        except SchedulerError:
            return True
        if time.monotonic() > deadline:
            return False
        time.sleep(0.1)
