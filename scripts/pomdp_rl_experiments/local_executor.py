"""Runs train commands on this machine, a few processes at a time (each uses one torch thread).

Each run's output goes to train.log in its folder; the sweep prints a line when a run starts or
ends, and a status line every status_every seconds.
"""

import subprocess
import time
from dataclasses import dataclass
from pathlib import Path

from .results import last_step, lock_holder, max_average_return, read_evaluations

SKIPPED = -1  # the code of a job not started because another process writes its folder

EXIT_MEANINGS = {2: "bad input", 3: "training fault: a non-finite loss",
                 75: "stopped by a signal with a checkpoint; the same sweep again resumes it"}


@dataclass
class Job:
    name: str
    command: list
    folder: Path
    steps: int
    resume: bool


def run_jobs(jobs, parallel=1, say=print, status_every=60.0):
    """Runs every job, at most `parallel` at once; returns {name: exit code}."""
    waiting, running, codes = list(jobs), {}, {}
    total, last_status = len(jobs), time.monotonic()
    try:
        while waiting or running:
            while waiting and len(running) < parallel:
                job = waiting.pop(0)
                holder = lock_holder(job.folder)
                if holder:  # started elsewhere since the sweep looked: its train.log is not ours to write
                    codes[job.name] = SKIPPED
                    say(f"skipping {job.name}: another process ({holder}) is writing its folder")
                    continue
                running[job.name] = (job, _start(job), time.monotonic())
                say(f"[{len(codes) + len(running)}/{total}] {'resuming' if job.resume else 'starting'} {job.name}")
            time.sleep(0.2)
            for name, (job, process, started) in list(running.items()):
                code = process.poll()
                if code is None:
                    continue
                del running[name]
                codes[name] = code
                say(_finished_line(job, code, time.monotonic() - started, len(codes), total))
            if running and time.monotonic() - last_status >= status_every:
                last_status = time.monotonic()
                say(_status_line(running, codes, len(waiting)))
    except KeyboardInterrupt:
        for job, process, _ in running.values():
            process.terminate()
        for job, process, _ in running.values():
            process.wait()
        say(f"interrupted: {len(running)} run(s) stopped; the same sweep again resumes them")
        raise
    return codes


def _start(job):
    job.folder.mkdir(parents=True, exist_ok=True)
    with open(job.folder / "train.log", "a") as log:
        return subprocess.Popen(job.command, stdout=log, stderr=subprocess.STDOUT)


def _finished_line(job, code, seconds, finished, total):
    took = _duration(seconds)
    if code == 0:
        best = max_average_return(read_evaluations(job.folder))
        return f"[{finished}/{total}] done {job.name} in {took}: best evaluation {best:.1f}"
    meaning = EXIT_MEANINGS.get(code, "failed")
    return (f"[{finished}/{total}] FAILED {job.name} after {took} (exit {code}, {meaning}); "
            f"see {job.folder / 'train.log'}")


def _status_line(running, codes, waiting):
    now = time.monotonic()
    progress = ", ".join(
        f"{name} {100.0 * last_step(job.folder) / job.steps:.0f}% ({_duration(now - started)})"
        for name, (job, _, started) in running.items())
    failed = sum(1 for c in codes.values() if c != 0)
    return f"running {progress}; {len(codes) - failed} done, {failed} failed, {waiting} waiting"


def _duration(seconds):
    seconds = int(round(seconds))
    if seconds < 60:
        return f"{seconds}s"
    if seconds < 3600:
        return f"{seconds // 60}m{seconds % 60:02d}s"
    return f"{seconds // 3600}h{seconds % 3600 // 60:02d}m"
