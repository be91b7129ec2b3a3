"""Where jobs run: a pool of local worker processes, or Ray tasks on a cluster.

Both run the same function, `redcube.campaign.job.run_job`, on the same `Job` values, and
report to the same `Events`; neither knows what a job does. Both record a job whose worker
died (`crash`) or that ran past the time limit (`timeout`) as failed and go on with the
others; both stop every worker they started when the campaign ends or is interrupted.

The local pool is written here rather than taken from `concurrent.futures`, because a
`ProcessPoolExecutor` whose worker dies breaks as a whole (every pending job fails with
it) and cannot stop one job that runs too long.
"""

from __future__ import annotations

import logging
import multiprocessing
import multiprocessing.connection
import os
import signal
import socket
import time
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

from redcube.campaign.job import failed_record
from redcube.campaign.plan import Job
from redcube.errors import RedcubeError

POLL_S = 0.2
"""How often the driver looks at its workers, time limits and progress."""
STOP_S = 2.0
"""How long a worker is given to end by itself before it is killed."""
START_FAILURES = 3
"""Workers in a row that die before they are ready: then the campaign stops (something is
wrong with the installation, not with a job)."""


class CampaignError(RedcubeError):
    """A campaign cannot go on (no Ray, no cluster, workers that cannot start)."""


class Events(Protocol):
    """What a backend tells the campaign while it runs."""

    def job_started(self, job: Job) -> None: ...

    def job_done(self, job: Job, record: dict[str, Any]) -> None: ...

    def worker_ready(self, seconds: float) -> None: ...

    def tick(self) -> None: ...


class Backend(Protocol):
    name: str

    def run(self, jobs: Sequence[Job], events: Events) -> None:
        """Run every job, reporting each result to `events`; KeyboardInterrupt passes
        through once every worker is stopped."""


def _timeout_message(limit: float) -> str:
    return f"the job ran longer than --job-timeout {limit:g} s and was stopped"


# -- local processes -------------------------------------------------------------------------
def worker_main(conn: Any, log_path: str | None) -> None:
    """A local worker: jobs in, records out, until told to stop (None) or the pipe closes.

    Ctrl-C is the driver's to handle (it stops the workers); what a job prints goes to the
    worker's log so that the progress display stays readable.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if log_path is not None:
        fd = os.open(log_path, os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o644)
        os.dup2(fd, 1)
        os.dup2(fd, 2)
        os.close(fd)
    from redcube.campaign.job import run_job

    conn.send(("ready", None))
    while True:
        try:
            job = conn.recv()
        except (EOFError, OSError):
            return
        if job is None:
            return
        conn.send(("done", run_job(job)))


@dataclass
class _Worker:
    index: int
    proc: Any
    conn: Any
    started: float
    log: Path | None
    ready: bool = False
    job: Job | None = None
    since: float = 0.0


@dataclass
class LocalBackend:
    """`workers` processes on this machine (spawned, so each starts clean)."""

    workers: int
    job_timeout: float | None = None
    log_dir: Path | None = None
    name: str = "local"
    startups: list[float] = field(default_factory=list)

    def run(self, jobs: Sequence[Job], events: Events) -> None:
        ctx = multiprocessing.get_context("spawn")
        pending = deque(jobs)
        pool: list[_Worker] = []
        self._next = 0
        self._early_deaths = 0
        clean = False
        try:
            while pending or any(w.job is not None for w in pool):
                busy = sum(w.job is not None for w in pool)
                while len(pool) < min(self.workers, len(pending) + busy):
                    pool.append(self._spawn(ctx))
                for w in pool:
                    if w.ready and w.job is None and pending:
                        job = pending.popleft()
                        w.conn.send(job)
                        w.job, w.since = job, time.monotonic()
                        events.job_started(job)
                waitables = [w.conn for w in pool] + [w.proc.sentinel for w in pool]
                multiprocessing.connection.wait(waitables, timeout=POLL_S)
                for w in list(pool):
                    if not self._service(w, events):
                        pool.remove(w)
                for w in list(pool):
                    if self._overdue(w):
                        self._kill(w)
                        pool.remove(w)
                        assert w.job is not None
                        events.job_done(
                            w.job,
                            failed_record(
                                w.job, "timeout", _timeout_message(self.job_timeout or 0)
                            ),
                        )
                events.tick()
            clean = True
        finally:
            self._stop(pool, graceful=clean)

    def _spawn(self, ctx: Any) -> _Worker:
        self._next += 1
        log = None
        if self.log_dir is not None:
            self.log_dir.mkdir(parents=True, exist_ok=True)
            log = self.log_dir / f"worker-{self._next}.log"
        parent, child = ctx.Pipe()
        proc = ctx.Process(
            target=worker_main,
            args=(child, str(log) if log else None),
            name=f"redcube-sweep-{self._next}",
            daemon=True,
        )
        proc.start()
        child.close()
        return _Worker(self._next, proc, parent, time.monotonic(), log)

    def _service(self, w: _Worker, events: Events) -> bool:
        """Read what the worker sent; False when it is gone (its job recorded as a crash)."""
        try:
            while w.conn.poll():
                kind, payload = w.conn.recv()
                if kind == "ready":
                    w.ready = True
                    seconds = time.monotonic() - w.started
                    self.startups.append(seconds)
                    events.worker_ready(seconds)
                elif kind == "done" and w.job is not None:
                    job, w.job = w.job, None
                    events.job_done(job, payload)
        except (EOFError, OSError):
            pass
        if w.proc.is_alive():
            return True
        w.proc.join(0.1)
        if w.job is not None:
            events.job_done(w.job, failed_record(w.job, "crash", self._death(w)))
            self._early_deaths = 0
        elif not w.ready:
            self._early_deaths += 1
            if self._early_deaths >= START_FAILURES:
                raise CampaignError(
                    f"worker processes die while starting ({self._early_deaths} in a row): "
                    + self._death(w)
                )
        return False

    def _death(self, w: _Worker) -> str:
        code = w.proc.exitcode
        if code is not None and code < 0:
            try:
                how = f"killed by {signal.Signals(-code).name}"
            except ValueError:
                how = f"killed by signal {-code}"
        else:
            how = f"exit code {code}"
        text = f"the worker process died ({how}) while running this job"
        tail = _tail(w.log)
        if tail:
            text += f"; its last output: {tail}"
        if w.log is not None:
            text += f" (all of it in {w.log})"
        return text

    def _overdue(self, w: _Worker) -> bool:
        return (
            self.job_timeout is not None
            and w.job is not None
            and time.monotonic() - w.since > self.job_timeout
        )

    @staticmethod
    def _kill(w: _Worker) -> None:
        w.proc.kill()
        w.proc.join(STOP_S)
        w.conn.close()

    def _stop(self, pool: list[_Worker], *, graceful: bool) -> None:
        for w in pool:
            if graceful and w.job is None:
                try:
                    w.conn.send(None)
                except OSError:
                    pass
            else:
                w.proc.terminate()
        deadline = time.monotonic() + STOP_S
        for w in pool:
            w.proc.join(max(0.0, deadline - time.monotonic()))
            if w.proc.is_alive():
                w.proc.kill()
                w.proc.join(STOP_S)
            w.conn.close()


def _tail(log: Path | None, lines: int = 3) -> str:
    if log is None:
        return ""
    try:
        text = log.read_text(encoding="utf-8", errors="replace")
    except OSError:
        return ""
    kept = [line.strip() for line in text.splitlines() if line.strip()][-lines:]
    return " | ".join(kept)[-400:]


# -- Ray ---------------------------------------------------------------------------------------
RAY_MISSING = (
    "the Ray backend needs Ray, which is not installed: "
    "pip install 'redcube[ray]' (or pip install 'ray>=2.9')"
)
RAY_OBJECT_STORE = 256 * 1024 * 1024
"""Object store of a local Ray instance: reports are small, and CI's /dev/shm may be too."""


def import_ray() -> Any:
    try:
        import ray
    except ImportError:
        raise CampaignError(RAY_MISSING) from None
    return ray


@dataclass
class RayBackend:
    """Ray tasks, one CPU each, on a local instance (`address` None) or a cluster.

    At most `jobs` tasks are in flight (default: the cluster's CPUs), so a task starts as
    soon as it is submitted and the time limit counts from then.
    """

    address: str | None = None
    jobs: int | None = None
    job_timeout: float | None = None
    name: str = "ray"

    def run(self, jobs: Sequence[Job], events: Events) -> None:
        ray = import_ray()
        from ray.exceptions import GetTimeoutError, RayError, WorkerCrashedError

        from redcube.campaign.job import run_job

        started_here = not ray.is_initialized()
        if started_here:
            self._init(ray)
        try:
            capacity = self.jobs or max(1, int(ray.cluster_resources().get("CPU", 1)))
            task = ray.remote(num_cpus=1, max_retries=0)(run_job)
            pending = deque(jobs)
            running: dict[Any, tuple[Job, float]] = {}
            try:
                while pending or running:
                    while pending and len(running) < capacity:
                        job = pending.popleft()
                        running[task.remote(job)] = (job, time.monotonic())
                        events.job_started(job)
                    done, _ = ray.wait(list(running), num_returns=len(running), timeout=POLL_S)
                    for ref in done:
                        job, _ = running.pop(ref)
                        try:
                            record = ray.get(ref, timeout=60)
                        except WorkerCrashedError as exc:
                            record = failed_record(job, "crash", _ray_crash(exc))
                        except (RayError, GetTimeoutError) as exc:
                            record = failed_record(job, "crash", _ray_crash(exc))
                        events.job_done(job, record)
                    now = time.monotonic()
                    for ref, (job, since) in list(running.items()):
                        if self.job_timeout is not None and now - since > self.job_timeout:
                            ray.cancel(ref, force=True)
                            running.pop(ref)
                            events.job_done(
                                job,
                                failed_record(job, "timeout", _timeout_message(self.job_timeout)),
                            )
                    events.tick()
            except BaseException:
                for ref in running:
                    ray.cancel(ref, force=True)
                raise
        finally:
            if started_here:
                ray.shutdown()

    def _init(self, ray: Any) -> None:
        os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
        options: dict[str, Any] = {
            "include_dashboard": False,
            "log_to_driver": False,
            "logging_level": logging.ERROR,
        }
        if self.address is None:
            # "local": a new instance of our own, even when a cluster runs on this machine
            options |= {
                "address": "local",
                "num_cpus": self.jobs,
                "object_store_memory": RAY_OBJECT_STORE,
            }
        else:
            reachable(self.address)
            options["address"] = self.address
        try:
            ray.init(**options)
        except (ConnectionError, RuntimeError, ValueError, TimeoutError) as exc:
            where = f"the Ray cluster at {self.address}" if self.address else "a local Ray instance"
            raise CampaignError(f"cannot start or reach {where}: {exc}") from None


def reachable(address: str, timeout_s: float = 10.0) -> None:
    """Refuse at once a cluster address nothing answers at (Ray itself retries for minutes).

    `auto` and addresses without a port are left to Ray, which says quickly when it finds
    no cluster.
    """
    host, _, port = address.removeprefix("ray://").rpartition(":")
    if not host or not port.isdigit():
        return
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=timeout_s).close()
    except OSError as exc:
        raise CampaignError(
            f"cannot start or reach the Ray cluster at {address}: {exc.strerror or exc}"
        ) from None


def _ray_crash(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    first = text[0] if text else type(exc).__name__
    return f"the Ray task failed ({type(exc).__name__}): {first}"[:600]
