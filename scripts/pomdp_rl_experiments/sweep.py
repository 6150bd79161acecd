"""sweep: expands an experiment file into runs and trains them, here or on a Slurm cluster."""

import argparse
import os
import sys
from pathlib import Path

from . import local_executor, slurm_executor
from .errors import BadInput, exit_code_of
from .experiment import load_experiment
from .local_executor import Job
from .cells import check_cell_settings
from .provenance import tree_builds
from .results import DONE, NEW, PARTIAL, lock_holder, read_config, run_state
from .registry import find_train, registry, use
from .train_tool import check_options, check_resumable, config_differences, expected_config, train_command

DESCRIPTION = """\
Expands an experiment file (config/experiments/, schema in docs/experiments.md) into runs of the
train tool and trains them into one folder per run name under --out. Finished runs (COMPLETE)
are skipped; interrupted ones (config.yaml but no COMPLETE) continue with train --resume. Before
anything runs, the train tool checks every run's options and every stopped run's checkpoint, and
every run folder that exists must hold the config of its run; bad input stops with a message
naming the file and field (exit 2).
"""

EPILOG = """\
examples:
  sweep config/experiments/reduced.yaml --out results/reduced --jobs 2
  sweep config/experiments/paper.yaml --dry-run
  sweep config/experiments/paper.yaml --executor slurm --sbatch-arg=--time=24:00:00
exit codes: 0 every run complete (or submitted), 1 a run failed, 2 bad input
"""


def parse_arguments(argv):
    parser = argparse.ArgumentParser(prog="sweep", description=DESCRIPTION, epilog=EPILOG,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("experiment", help="experiment file (YAML)")
    parser.add_argument("--out", help="results tree, one folder per run (default: runs/<experiment name>)")
    parser.add_argument("--jobs", type=int, help="runs at once: local processes (default 1), or the most "
                                                 "array tasks Slurm runs at once (default: no limit)")
    parser.add_argument("--executor", choices=("local", "slurm"), default="local",
                        help="local processes, or a Slurm job array submitted with sbatch (default local)")
    parser.add_argument("--dry-run", action="store_true", help="check everything and list the runs; train nothing")
    parser.add_argument("--train", help="the train tool (default: the package's own)")
    parser.add_argument("--wait", action="store_true", help="slurm: wait until the job array has finished")
    parser.add_argument("--sbatch-arg", action="append", default=[], metavar="ARG",
                        help="slurm: an extra #SBATCH line, e.g. --sbatch-arg=--partition=long (repeatable)")
    parser.add_argument("--status-every", type=float, default=60.0, metavar="SECONDS",
                        help="seconds between status lines while runs train (default 60)")
    parser.add_argument("--until-decided", action="store_true",
                        help="the experiment's claims (claims:, with sequential: {block, cap}): look at their "
                             "verdicts, add a block of seeds to the cells of the claims still not shown, train "
                             "them, look again, until every claim is decided or the cap is reached; each look is "
                             "recorded in OUT/looks/<experiment>.yaml")
    parser.add_argument("--look-only", action="store_true",
                        help="with --until-decided: record the look at the seeds there now and name the next "
                             "block, train nothing (for a study whose build trains its blocks elsewhere)")
    parser.add_argument("--allow-other-build", action="store_true",
                        help="train into a results tree that holds runs of another build (a study is one build: "
                             "refused without this; each new run's provenance.yaml records the override)")
    args = parser.parse_args(argv)
    if args.jobs is not None and args.jobs < 1:
        parser.error("--jobs: must be >= 1")
    return args


def say(line):
    print(line, flush=True)


def main(argv=None):
    args = parse_arguments(sys.argv[1:] if argv is None else argv)
    return exit_code_of(lambda: sweep(args))


def sweep(args):
    if args.executor == "slurm" and not args.dry_run:
        slurm_executor.check_slurm()
    train = find_train(args.train)
    use(train)  # the experiment's names are checked against this tool's registries
    experiment = load_experiment(args.experiment)
    out = Path(args.out) if args.out else Path("runs") / experiment.name
    if args.look_only and not args.until_decided:
        raise BadInput("--look-only: only with --until-decided")
    if args.until_decided:
        return until_decided(experiment, out, train, args)
    return run_experiment(experiment, out, train, jobs=args.jobs, executor=args.executor, dry_run=args.dry_run,
                          wait=args.wait, sbatch_args=args.sbatch_arg, status_every=args.status_every,
                          allow_other_build=args.allow_other_build)


def run_experiment(experiment, out, train, jobs=None, executor="local", dry_run=False, wait=False,
                   sbatch_args=(), status_every=60.0, allow_other_build=False):
    """Checks the experiment's runs against the train tool and the results tree, then trains the
    unfinished ones; returns the exit code. Raises BadInput before anything runs."""
    runs = experiment.runs
    states = {run.name: run_state(out / run.name) for run in runs}
    note = check_one_build(out, train, allow_other_build)
    try:
        check_cell_settings([(run.name, expected_config(run)) for run in runs])
    except BadInput as e:
        raise BadInput(f"{experiment.source}: the seeds of a cell must share every other setting: {e}")

    check_existing_folders(runs, states, out, train)
    to_check = [run for run in runs if states[run.name] == NEW]
    if to_check:
        say(f"checking the options of {len(to_check)} run(s) with the train tool")
        refused = check_options(train, to_check, jobs=min(os.cpu_count() or 1, 4), progress=say)
        if refused:
            by_message = {}
            for name, message in refused.items():
                by_message.setdefault(message, []).append(name)
            raise BadInput(f"{experiment.source}: the train tool refuses the options of " + _list_problems(
                [f"{_names(names)}: {message}" for message, names in by_message.items()]))

    steps = sorted({run.options["steps"] for run in runs})
    count = {s: sum(1 for run in runs if states[run.name] == s) for s in (DONE, PARTIAL, NEW)}
    say(f"experiment {experiment.name} ({experiment.source}): {len(runs)} runs of "
        f"{' or '.join(str(s) for s in steps)} steps, results in {out}: {count[DONE]} done, "
        f"{count[PARTIAL]} to resume, {count[NEW]} to start")

    locked = {run.name: lock_holder(out / run.name) for run in runs if states[run.name] == PARTIAL}
    for name, holder in locked.items():
        if holder:
            say(f"skipping {name}: another process ({holder}) is writing its folder; the same sweep again "
                "picks it up once that process has ended")
    unresumable = check_resumable(train, [(run, out / run.name) for run in runs
                                          if states[run.name] == PARTIAL and not locked.get(run.name)])
    if unresumable:
        raise BadInput(f"the train tool {train} would not resume " + _list_problems(
            [f"{name}: {message}" for name, message in unresumable.items()])
            + "; resume them with the build that wrote them (--train), or move them away and start again")
    to_run = [Job(run.name, train_command(train, run, out / run.name, resume=states[run.name] == PARTIAL, note=note),
                  out / run.name, run.options["steps"], resume=states[run.name] == PARTIAL)
              for run in runs if states[run.name] != DONE and not locked.get(run.name)]
    if dry_run:
        for run in runs:
            label = {DONE: "done", PARTIAL: "resume", NEW: "new"}[states[run.name]]
            job = next((j for j in to_run if j.name == run.name), None)
            say(f"  {label:6} {run.name}" + (f": {' '.join(job.command)}" if job else ""))
        say("dry run: nothing was started")
        return 0
    if not to_run:
        say("nothing to run here: the other runs are being written elsewhere" if any(locked.values())
            else "every run is complete")
        return 0
    if executor == "slurm":
        return run_on_slurm(experiment, to_run, train, out, jobs, wait, sbatch_args, status_every)
    return run_locally(to_run, jobs, status_every)


def until_decided(experiment, out, train, args):
    """Seeds until decided (claims.py): look at the claims' verdicts, add a block of seeds to the
    own cells of the claims still `not shown`, train them, look again, to the cap. Each look is
    recorded in OUT/looks/<experiment>.yaml once its seeds are all COMPLETE: its seeds, the seeds
    added, alpha at each look, the boundary and every verdict. Returns the exit code."""
    import dataclasses
    import yaml
    from .claims import current_verdicts, looks_path, planned_looks, read_looks
    from .experiment import Run
    claims = experiment.claims
    if claims is None or claims.sequential is None:
        raise BadInput(f"{experiment.source}: --until-decided needs claims with sequential: {{block, cap}}")
    by_cell = {}
    for run in experiment.runs:
        by_cell.setdefault(run.name.rsplit("_s", 1)[0], run)
    path = looks_path(out, experiment.name)
    looks = read_looks(out, experiment.name)
    added = list(looks[-1]["added"]) if looks else []
    while True:
        found, looks = current_verdicts(claims, out, experiment.name, added)
        seeds = sorted(set(claims.seeds) | set(added))
        family = next(iter(claims.families.values()))
        entry = {"look": len(looks) + 1, "seeds": seeds, "added": added,
                 "alpha_per_look": family.alpha / planned_looks(claims), "planned_looks": planned_looks(claims),
                 "boundary": "alpha split equally over the planned looks (Bonferroni over looks)",
                 "verdicts": {v.claim.name: {"verdict": v.verdict.split(" (at look")[0],
                                             "p_adjusted": None if v.p_adjusted != v.p_adjusted else round(v.p_adjusted, 6),
                                             "runs": [v.n_better, v.n_than]} for v in found}}
        if looks and looks[-1]["added"] == added:
            entry["look"] = looks[-1]["look"]
            looks[-1] = entry  # the same look again: its verdicts as the runs give them now
        else:
            looks.append(entry)
        if not args.dry_run:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(yaml.safe_dump(looks, sort_keys=False))
        say(f"look {entry['look']} of {planned_looks(claims)} at {len(seeds)} seeds (alpha "
            f"{entry['alpha_per_look']:.4g} each): " + "; ".join(f"{v.claim.name} {v.verdict}" for v in found))
        open_claims = [v.claim for v in found if v.verdict == "not shown"]
        if not open_claims:
            say("every claim is decided")
            return 0
        if len(seeds) >= claims.sequential.cap:
            say(f"the cap of {claims.sequential.cap} seeds is reached; {len(open_claims)} claim(s) stay not shown")
            return 0
        block = list(range(max(seeds) + 1, max(seeds) + 1 + min(claims.sequential.block,
                                                                   claims.sequential.cap - len(seeds))))
        cells = sorted({cell for c in open_claims for cell in (c.better, c.than) if "/" not in cell})
        runs = tuple(Run(f"{cell}_s{seed}", dict(by_cell[cell].options, seed=seed)) for cell in cells for seed in block)
        say(f"next block: seeds {block[0]}-{block[-1]} of {', '.join(cells)} ({len(runs)} runs)")
        if args.look_only:
            if any(run_state(out / run.name) != DONE for run in runs):
                return 0  # the next look, once they are trained
            added = sorted(set(added) | set(block))
            continue
        code = run_experiment(dataclasses.replace(experiment, runs=runs), out, train, jobs=args.jobs,
                              executor=args.executor, dry_run=args.dry_run, wait=args.wait,
                              sbatch_args=args.sbatch_arg, status_every=args.status_every,
                              allow_other_build=args.allow_other_build)
        if code != 0 or args.dry_run or (args.executor == "slurm" and not args.wait):
            return code
        waiting = [run.name for run in runs if run_state(out / run.name) != DONE]
        if waiting:  # trained elsewhere now: the next look waits for them (the same command again)
            say(f"the next look waits for {_names(waiting)} (being written by another process)")
            return 0
        added = sorted(set(added) | set(block))


def check_one_build(out, train, allow_other_build):
    """A study is one build: refuses a results tree holding runs of another build than the train
    tool's (each run folder's provenance.yaml names its build), or runs whose build is unknown,
    naming both builds. With allow_other_build, returns the note each new run's provenance.yaml
    gets; otherwise None."""
    tool_build = registry().build or "unknown (a train tool that predates provenance)"
    builds = tree_builds(out)
    other = {build: names for build, names in builds.items() if build != tool_build}
    if not other:
        return None
    described = "; ".join(f"build {build}: {_names(sorted(names))}" for build, names in sorted(other.items()))
    if not allow_other_build:
        raise BadInput(f"{out} holds runs of another build than the train tool {train} (build {tool_build}): "
                       f"{described}. A study is one build: train with the study's build (--train), use another "
                       "--out, or pass --allow-other-build (recorded in each new run's provenance.yaml)")
    say(f"warning: {out} holds runs of other builds ({described}); --allow-other-build: the new runs of build "
        f"{tool_build} record it")
    return f"added by sweep --allow-other-build to a tree holding runs of builds {', '.join(sorted(other))}"


def check_existing_folders(runs, states, out, train):
    """Every run folder that exists must hold its run's config, or resuming it would mix runs."""
    existing = [run for run in runs if states[run.name] != NEW]
    if not existing:
        return
    problems = []
    for run in existing:
        found = read_config(out / run.name)
        for option, have, want in config_differences(expected_config(run), found):
            if option == "format_version":
                problems.append(f"{out / run.name / 'config.yaml'}: format_version: the folder's run was written "
                                f"in results format {_shown(have)}, the train tool {train} writes format "
                                f"{_shown(want)}; resume it with the build that wrote it (--train), or start it "
                                "in another --out")
                break
            problems.append(f"{out / run.name / 'config.yaml'}: {option}: the folder's run has "
                            f"{_shown(have)}, the experiment gives {_shown(want)}")
            break  # the first difference names the mismatch; the rest follow from it
    if problems:
        raise BadInput("run folders hold other runs than the experiment's (move them away, or use "
                       "another --out): " + _list_problems(problems))


def run_locally(jobs, parallel, status_every):
    codes = local_executor.run_jobs(jobs, parallel=parallel or 1, say=say, status_every=status_every)
    failed = sorted(name for name, code in codes.items() if code not in (0, local_executor.SKIPPED))
    skipped = sorted(name for name, code in codes.items() if code == local_executor.SKIPPED)
    if failed:
        say(f"{len(failed)} of {len(jobs)} runs failed: {', '.join(failed)}")
        return 1
    if skipped:
        say(f"{len(jobs) - len(skipped)} runs complete; {', '.join(skipped)} are being written by other processes")
        return 0
    say(f"all {len(jobs)} runs complete")
    return 0


def run_on_slurm(experiment, jobs, train, out, max_running, wait, sbatch_args, status_every):
    script = slurm_executor.write_array_script(out / "slurm" / f"{experiment.name}.sh", jobs, train,
                                               experiment.name, max_running=max_running,
                                               sbatch_args=sbatch_args)
    job_id = slurm_executor.submit(script)
    say(f"submitted {script} as Slurm job {job_id}: {len(jobs)} array tasks; logs in {script.parent}; "
        f"watch with: squeue -j {job_id}")
    if not wait:
        return 0
    done = slurm_executor.wait(job_id, jobs, say=say, poll=2.0, status_every=status_every)
    missing = sorted(name for name, ok in done.items() if not ok)
    if missing:
        say(f"{len(missing)} of {len(jobs)} runs did not complete: {', '.join(missing)} "
            f"(see the logs in {script.parent}; the same sweep again resumes them)")
        return 1
    say(f"all {len(jobs)} runs complete")
    return 0


def _names(names, most=3):
    shown = ", ".join(names[:most]) + (f" and {len(names) - most} more" if len(names) > most else "")
    return ("run " if len(names) == 1 else "runs ") + shown


def _shown(value):
    return "no value" if value is None else repr(value)


def _list_problems(problems, most=10):
    shown = "; ".join(problems[:most])
    return shown + (f"; and {len(problems) - most} more" if len(problems) > most else "")
