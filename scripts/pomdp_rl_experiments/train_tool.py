"""The train tool seen from Python: the command of a run, and two questions asked of the tool
itself before anything runs:

- does it accept a run's options? (check_options)
- would it resume a stopped run's checkpoint? (check_resumable)
- which config.yaml would a run write? (expected_config, from the defaults of train --describe;
  compared with the run folders that exist)
"""

import functools
import json
import re
import subprocess
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import yaml

from .errors import BAD_INPUT_EXIT_CODE, BadInput
from .registry import find_tool, find_train, registry  # noqa: F401 (find_tool, find_train: where tools are)
from .train_options import train_arguments

def train_command(train, run, run_folder, resume, note=None):
    """The command that trains a run into its folder, or continues it there; `note` goes into a
    new run's provenance.yaml."""
    return ([train] + train_arguments(run.options) + ["--out", str(run_folder)] + (["--resume"] if resume else [])
            + (["--note", note] if note and not resume else []))


def check_options(train, runs, jobs=1, progress=None):
    """Lets the train tool check each run's options without training anything (train --check:
    it builds the run's config, task, variant and agent, writes nothing, and exits 0 or 2 with a
    message naming the field). The seed never makes options bad, so runs that differ only by
    seed are checked once. Returns {run name: message} for the runs whose options it refuses.

    A train tool that knows --check-each checks them all in one process (split over `jobs`
    processes); one built before it, in a process each. One built before --check (a study's own
    build, kept so that its runs stay alike) is asked to resume from an empty folder instead: it
    builds and checks everything the same way, and then finds no run to resume.
    """
    distinct = {}
    for run in runs:
        distinct.setdefault(repr(sorted(run.options_without_seed().items())), []).append(run)
    groups = list(distinct.values())
    knows_check = _knows(train, "--check")
    refused = {}

    with tempfile.TemporaryDirectory(prefix="pomdp_rl_check_") as scratch:
        if _knows(train, "--check-each"):
            commands = [train_arguments(group[0].options) for group in groups]
            verdicts = _check_each(train, commands, jobs, Path(scratch), "checking options", progress)
        else:
            def check(i):
                if knows_check:
                    command = [train] + train_arguments(groups[i][0].options) + ["--check"]
                else:
                    command = train_command(train, groups[i][0], Path(scratch) / f"probe_{i}", resume=True)
                result = subprocess.run(command, capture_output=True, text=True)
                message = (result.stderr.strip() or result.stdout.strip()).removeprefix("error: ")
                if not knows_check and message.startswith("out: no run to resume"):
                    return None
                if result.returncode not in (0, BAD_INPUT_EXIT_CODE):
                    raise RuntimeError(f"the train tool {train} failed (exit {result.returncode}) while "
                                       f"checking options: {message}")
                return message if result.returncode == BAD_INPUT_EXIT_CODE else None

            with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
                verdicts = []
                for i, message in enumerate(pool.map(check, range(len(groups)))):
                    if progress and (i + 1) % 20 == 0:
                        progress(f"  checked {i + 1}/{len(groups)}")
                    verdicts.append(message)
        for group, message in zip(groups, verdicts):
            if message:
                for run in group:
                    refused[run.name] = message
    return refused


def check_resumable(train, runs_and_folders):
    """Lets the train tool check, for each stopped run, what its resume would find (train --check
    --resume: the run's checkpoint against its manifest, and the results and checkpoint formats it
    was written in), writing nothing. Returns {run name: message} for the runs it would refuse.
    A train tool built before --check cannot be asked: nothing is refused then, and a run it
    cannot resume fails when it starts, its folder left as it was."""
    if not runs_and_folders or not _knows(train, "--check"):
        return {}
    commands = [train_command(train, run, folder, resume=True)[1:] + ["--check"] for run, folder in runs_and_folders]
    if _knows(train, "--check-each"):
        with tempfile.TemporaryDirectory(prefix="pomdp_rl_check_") as scratch:
            verdicts = _check_each(train, commands, 1, Path(scratch), "checking checkpoints")
    else:
        verdicts = []
        for (run, _), command in zip(runs_and_folders, commands):
            result = subprocess.run([train] + command, capture_output=True, text=True)
            message = (result.stderr.strip() or result.stdout.strip()).removeprefix("error: ")
            if result.returncode not in (0, BAD_INPUT_EXIT_CODE):
                raise RuntimeError(f"the train tool {train} failed (exit {result.returncode}) while checking the "
                                   f"checkpoint of {run.name}: {message}")
            verdicts.append(message if result.returncode == BAD_INPUT_EXIT_CODE else None)
    return {run.name: message for (run, _), message in zip(runs_and_folders, verdicts) if message}


def _check_each(train, commands, jobs, scratch, what, progress=None):
    """train --check-each over `commands` (each a train command's arguments), split over up to
    `jobs` processes: for each command in order, the message of its refusal, or None."""
    parts = max(1, min(jobs, len(commands)))
    chunks = [list(range(len(commands)))[p::parts] for p in range(parts)]

    def check(p):
        listing = scratch / f"runs_{p}.jsonl"
        listing.write_text("".join(json.dumps([str(a) for a in commands[i]]) + "\n" for i in chunks[p]))
        result = subprocess.run([train, "--check-each", str(listing)], capture_output=True, text=True)
        if result.returncode != 0:
            message = (result.stderr.strip() or result.stdout.strip()).removeprefix("error: ")
            raise RuntimeError(f"the train tool {train} failed (exit {result.returncode}) while {what}: {message}")
        return yaml.safe_load(result.stdout) or []

    verdicts = [None] * len(commands)
    with ThreadPoolExecutor(max_workers=parts) as pool:
        for p, entries in enumerate(pool.map(check, range(parts))):
            if len(entries) != len(chunks[p]):
                raise RuntimeError(f"the train tool {train} answered {len(entries)} of {len(chunks[p])} runs "
                                   f"while {what}")
            for i, entry in zip(chunks[p], entries):
                verdicts[i] = None if entry["ok"] else entry["message"]
    if progress and len(commands) >= 20:
        progress(f"  checked {len(commands)}/{len(commands)}")
    return verdicts


@functools.lru_cache(maxsize=None)
def _help_text(train, modified):  # `modified`: the tool's mtime, so that a rebuilt tool is asked again
    return subprocess.run([train, "--help"], capture_output=True, text=True).stdout


def _knows(train, flag):
    """Whether the train tool has `flag` (one built before it does not)."""
    try:
        modified = Path(train).stat().st_mtime_ns
    except OSError:
        modified = None
    return re.search(re.escape(flag) + r"(?![\w-])", _help_text(str(train), modified)) is not None


def expected_config(run):
    """The config.yaml that the train tool writes for the run: its algorithm's defaults and its options."""
    known = registry()
    options = dict(run.options)
    if str(options.get("task", "")).endswith((".yaml", ".yml")):  # a task file: the run goes by its name
        options["task"] = task_file_name(options["task"])
        options["task_file"] = f"task/{options['task']}.yaml"  # the run's copy
    if "observer" in options:  # config.yaml holds it canonical: "stack:4" is written "stack:k=4"
        options["observer"] = known.canonical_observer(options["observer"])
    return dict(known.defaults(options["algo"]), format_version=known.results_format_version, **options)


def task_file_name(path):
    """The name a task file gives its task (the train tool checks the rest of it)."""
    try:
        data = yaml.safe_load(Path(path).read_text())
    except (OSError, yaml.YAMLError) as e:
        raise BadInput(f"task: cannot read the task file {path} ({getattr(e, 'strerror', None) or e})")
    if not isinstance(data, dict) or not isinstance(data.get("name"), str):
        raise BadInput(f"task: {path}: name: is required (the task's name in run folders and reports)")
    return data["name"]


def config_differences(expected, found):
    """[(option, found value, expected value)] where a run folder's config.yaml differs. An
    option the folder lacks that the run has at its default passes, as the train tool's resume
    lets it: the folder was written before the option existed, and ran as its default runs."""
    defaults = registry().defaults(expected["algo"]) if registry().algorithm(expected.get("algo")) else {}
    differences = []
    for option in list(expected) + [k for k in found if k not in expected]:
        want, have = expected.get(option), found.get(option)
        if option not in found and option in defaults and _same_value(want, defaults[option]):
            continue
        if not _same_value(want, have):
            differences.append((option, have, want))
    return differences


def _same_value(a, b):
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool) \
            and not isinstance(b, bool):
        return a == b or abs(a - b) <= 1e-12 * max(abs(a), abs(b))
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_same_value(x, y) for x, y in zip(a, b))
    return a == b
