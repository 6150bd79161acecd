"""Runs train commands as one Slurm job array: one array task per run.

Every task runs the same train command; when the run's folder already holds a config.yaml (the
task was preempted and requeued, or an earlier submission was cancelled) it adds --resume and
continues from the last checkpoint. A finished run (COMPLETE) exits at once.

Preemption and time limits: the script asks Slurm for SIGUSR1 five minutes before the time
limit (--signal=B:USR1@300) and passes it, or a SIGTERM of a preemption, to the train process,
which checkpoints at its next step and exits with STOPPED_BY_SIGNAL; the task then requeues
itself, and its next start resumes the run where it stopped: no step is lost or taken twice.
"""

import shlex
import shutil
import subprocess
import time
from pathlib import Path

from .errors import BadInput
from .results import DONE, run_state

STOPPED_BY_SIGNAL = 75  # the train tool's exit code after a signal: checkpoint written


def check_slurm():
    missing = [command for command in ("sbatch", "squeue") if shutil.which(command) is None]
    if missing:
        raise BadInput(f"executor: Slurm is not available here: {' and '.join(missing)} not on PATH "
                       "(install slurm-wlm and set SLURM_CONF for your cluster, or use --executor local)")


def write_array_script(path, jobs, train, experiment_name, max_running=None, sbatch_args=()):
    """Writes the job-array script of the jobs (local_executor.Job) and returns its path."""
    path = Path(path).resolve()  # the tasks may start in another folder than the sweep
    path.parent.mkdir(parents=True, exist_ok=True)
    array = f"0-{len(jobs) - 1}" + (f"%{max_running}" if max_running else "")
    log = path.parent / f"{experiment_name}_%A_%a.log"
    lines = [
        "#!/bin/bash",
        f"# Job array of the experiment {experiment_name}: one task per run, written by scripts/sweep.",
        "# Submitting the same sweep again skips the finished runs and resumes the others.",
        f"#SBATCH --job-name=pomdp_rl_{experiment_name}",
        f"#SBATCH --array={array}",
        "#SBATCH --requeue",
        "#SBATCH --signal=B:USR1@300",  # to the script, which passes it on to train
        "#SBATCH --ntasks=1",
        "#SBATCH --cpus-per-task=1",
        f"#SBATCH --output={log}",
        "#SBATCH --open-mode=append",  # a requeued task adds to its log instead of starting it anew
    ] + [f"#SBATCH {arg}" for arg in sbatch_args] + [
        "set -eu",
        'case "$SLURM_ARRAY_TASK_ID" in',
    ]
    for i, job in enumerate(jobs):
        arguments = " ".join(shlex.quote(a) for a in _arguments_without_out(job.command))
        lines.append(f"  {i}) run={shlex.quote(job.name)}; folder={shlex.quote(str(Path(job.folder).resolve()))}; "
                     f"arguments=({arguments}) ;;")
    lines += [
        '  *) echo "no run for array task $SLURM_ARRAY_TASK_ID" >&2; exit 2 ;;',
        "esac",
        'echo "run $run (array task $SLURM_ARRAY_TASK_ID, restart ${SLURM_RESTART_COUNT:-0}) on $(hostname)"',
        'if [ -f "$folder/COMPLETE" ]; then echo "already complete"; exit 0; fi',
        "resume=()",
        '# a requeued task finds the config.yaml of its first start: continue from its last checkpoint',
        'if [ -f "$folder/config.yaml" ]; then resume=(--resume); fi',
        f'{shlex.quote(train)} "${{arguments[@]}}" --out "$folder" "${{resume[@]}}" &',
        "child=$!",
        "# Slurm's warning before the time limit (USR1) and a preemption (TERM) go to train, which",
        "# checkpoints and exits; wait returns early on a trapped signal, so wait until train is gone.",
        "trap 'kill -USR1 $child 2>/dev/null' USR1",
        "trap 'kill -TERM $child 2>/dev/null' TERM",
        "set +e",
        'while :; do wait "$child"; code=$?; kill -0 "$child" 2>/dev/null || break; done',
        f'if [ "$code" -eq {STOPPED_BY_SIGNAL} ]; then',
        '  echo "stopped by a signal with a checkpoint: requeueing"',
        '  scontrol requeue "${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}"',
        "fi",
        'exit "$code"',
    ]
    path.write_text("\n".join(lines) + "\n")
    path.chmod(0o755)
    return path


def _arguments_without_out(command):
    """The train arguments of a job's command, without the train path, --out DIR and --resume."""
    arguments, skip = [], False
    for a in command[1:]:
        if skip:
            skip = False
        elif a == "--out":
            skip = True
        elif a != "--resume":
            arguments.append(a)
    return arguments


def submit(script):
    """Submits the script with sbatch; returns the job id."""
    result = subprocess.run(["sbatch", "--parsable", str(script)], capture_output=True, text=True)
    if result.returncode != 0:
        raise RuntimeError(f"sbatch failed: {result.stderr.strip() or result.stdout.strip()}")
    return result.stdout.strip().split(";")[0]


def wait(job_id, jobs, say=print, poll=5.0, status_every=60.0):
    """Waits until no task of the job is pending or running; returns {run name: done?}."""
    last_status = 0.0
    while True:
        result = subprocess.run(["squeue", "-h", "-j", job_id, "-o", "%T"], capture_output=True, text=True)
        if result.returncode != 0:
            if "Invalid job id" in result.stderr:
                break  # finished long enough ago for the controller to forget it
            raise RuntimeError(f"squeue failed: {result.stderr.strip()}")
        states = result.stdout.split()
        if not states:
            break
        if time.monotonic() - last_status >= status_every:
            last_status = time.monotonic()
            done = sum(1 for job in jobs if run_state(job.folder) == DONE)
            counts = ", ".join(f"{states.count(s)} {s.lower()}" for s in sorted(set(states)))
            say(f"slurm job {job_id}: {counts}; {done}/{len(jobs)} runs done")
        time.sleep(poll)
    return {job.name: run_state(job.folder) == DONE for job in jobs}
