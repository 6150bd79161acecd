"""diagnose: the paper's staged workflow for hidden partial observability on one task.

Stage 1 (detection) trains PPO, TD3 and SAC with the same budget and seeds. PPO beating both
significantly is the performance inversion that the paper reads as a sign of partial
observability. Stage 2 (multi-step integration) then trains MTD3(n) and MSAC(n) for a few n
(the paper's 3, 5, 7) and names the n that recovers the most. The paper's stages 3 and 4
(more observations, recurrent networks) change the task or the model and are left to the user.
"""

import argparse
import math
import os
import re
import statistics
import sys
from pathlib import Path

import yaml

from . import yaml_input
from .errors import BadInput, exit_code_of
from .experiment import experiment_from_data
from .results import DONE, max_average_return, read_evaluations, run_state
from .stats import student_t_test
from .sweep import run_experiment
from .train_tool import check_options
from .train_options import check_option
from .registry import find_train, registry, use

DESCRIPTION = """\
Stage 1 trains PPO, TD3 and SAC on the task and variant (through the sweep machinery: finished
runs in --out are reused, interrupted ones resume) and tests with two-sided Student t-tests over
seeds whether PPO beats both: a performance inversion, which flags partial observability. If it
does (or with --force-stage2), Stage 2 trains MTD3(n) and MSAC(n) for each --n and reports which
n recovers the most; --recommend-only writes the Stage 2 experiment file and its command instead
of running it. Writes stage1.yaml, stage2.yaml and diagnosis.md to --out.
"""

# The paper's algorithms of each stage, by their labels; the registry names their algorithms.
STAGE1 = ("PPO", "TD3", "SAC")  # Stage 2: the multi-step forms of the last two
OWN_OPTIONS = ("task", "variant", "algo", "n", "steps", "seed")


def parse_arguments(argv):
    parser = argparse.ArgumentParser(prog="diagnose", description=DESCRIPTION,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--task", required=True, help="task, e.g. hopper")
    parser.add_argument("--variant", help="partial-observability variant, e.g. rn (default: the fully observed one, mdp)")
    parser.add_argument("--steps", type=int, required=True, help="environment steps of every run")
    parser.add_argument("--seeds", type=int, default=3, help="seeds per algorithm, 0..N-1 (default 3, at least 2)")
    parser.add_argument("--out", required=True, help="results folder of the diagnostic's runs")
    parser.add_argument("--n", type=int, nargs="+", default=[3, 5, 7], help="Stage 2 multi-step sizes (default 3 5 7)")
    parser.add_argument("--jobs", type=int, default=1, help="runs at once (default 1)")
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                        help="a train option for every algorithm that has it, e.g. --set start_steps=1000")
    parser.add_argument("--recommend-only", action="store_true", help="recommend Stage 2, do not run it")
    parser.add_argument("--force-stage2", action="store_true", help="Stage 2 even without an inversion")
    parser.add_argument("--train", help="the train tool (default: the package's own)")
    parser.add_argument("--status-every", type=float, default=60.0, metavar="SECONDS",
                        help="seconds between status lines while runs train (default 60)")
    return parser.parse_args(argv)


def main(argv=None):
    args = parse_arguments(sys.argv[1:] if argv is None else argv)
    return exit_code_of(lambda: diagnose(args))


def diagnose(args):
    if args.seeds < 2:
        raise BadInput(f"seeds: at least 2 are needed for a t-test, got {args.seeds}")
    if args.jobs < 1:
        raise BadInput(f"jobs: must be >= 1, got {args.jobs}")
    for n in args.n:
        if n < 2:
            raise BadInput(f"n: Stage 2 sizes must be >= 2 (n = 1 is TD3 and SAC), got {n}")
    train = find_train(args.train)
    use(train)
    args.variant = args.variant or registry().fully_observed
    for name, value in (("task", args.task), ("variant", args.variant), ("steps", args.steps)):
        message = check_option(name, value)
        if message:
            raise BadInput(f"{name}: {message}")
    out = Path(args.out)
    known = registry()
    ppo, td3, sac = (known.algorithm_labelled(label) for label in STAGE1)
    stage1_algos = (ppo, td3, sac)
    stage2_algos = [(known.multi_step_form(vanilla), n) for vanilla in (td3, sac) for n in args.n]
    sets = _parse_sets(args.set)
    defaults = {algo: known.defaults(algo) for algo in stage1_algos + tuple(a for a, _ in stage2_algos)}
    for name in sets:
        if name in OWN_OPTIONS:
            raise BadInput(f"set: {name} is the diagnostic's own (allowed: the other train options)")
        if not any(name in defaults[algo] for algo in defaults):
            raise BadInput(f"set: {name}: no algorithm of the diagnostic has this option")

    def bundle(algo, n=None):
        options = {"algo": algo, **({"n": n} if n else {})}
        options.update({k: v for k, v in sets.items() if k in defaults[algo]})
        return {"name": algo + (f"_{n}" if n else ""), "set": options}

    def experiment_data(algos, what):
        return {"description": f"{what} of the diagnostic on {args.task} ({args.variant}), {args.steps} steps",
                "base": {"steps": args.steps},
                "axes": {"task": [args.task],
                         "variant": [{"name": _name_part(args.variant), "set": {"variant": args.variant}}],
                         "algo": algos},
                "seeds": list(range(args.seeds))}

    stage1_data = experiment_data([bundle(a) for a in stage1_algos], "Stage 1 (detection)")
    stage2_data = experiment_data([bundle(a, n) for a, n in stage2_algos], "Stage 2 (multi-step integration)")
    stage1 = experiment_from_data(stage1_data, source=str(out / "stage1.yaml"), name="stage1")
    stage2 = experiment_from_data(stage2_data, source=str(out / "stage2.yaml"), name="stage2")
    # The train tool's verdict on every run of both stages (a bad variant, an option's value)
    # before the stage files or the folder are written.
    one_seed = {repr(sorted((k, v) for k, v in run.options.items() if k != "seed")): run
                for run in stage1.runs + stage2.runs}
    refused = check_options(train, list(one_seed.values()), jobs=min(os.cpu_count() or 1, 4))
    if refused:
        name, message = next(iter(refused.items()))
        raise BadInput(f"the train tool refuses {name}: {message}")
    out.mkdir(parents=True, exist_ok=True)
    for file_name, data in (("stage1.yaml", stage1_data), ("stage2.yaml", stage2_data)):
        (out / file_name).write_text(yaml.safe_dump(data, sort_keys=False))

    print(f"Stage 1: PPO, TD3 and SAC on {args.task} ({args.variant}), {args.steps} steps, {args.seeds} seeds",
          flush=True)
    code = run_experiment(stage1, out, train, jobs=args.jobs, status_every=args.status_every)
    if code != 0:
        return code
    returns = _returns(stage1, out)
    inversion, stage1_text = detection(returns["PPO"], returns["TD3"], returns["SAC"])
    lines = [f"# Diagnosis of {args.task} ({args.variant})", "",
             f"Budget: {args.steps} steps per run, seeds 0..{args.seeds - 1}; runs in {out}.", "",
             "## Stage 1: detection", ""] + stage1_text + [""]

    run_stage2 = inversion or args.force_stage2
    stage2_command = f"rosrun pomdp_rl sweep {out / 'stage2.yaml'} --out {out} --jobs {args.jobs}"
    if not run_stage2:
        lines += ["## Stage 2: multi-step integration", "",
                  "Not needed: without an inversion the observations look complete enough for TD3 and SAC; "
                  "tune them as usual (or run it anyway with --force-stage2).", ""]
    elif args.recommend_only:
        lines += ["## Stage 2: multi-step integration (recommended, not run)", "",
                  f"Train MTD3(n) and MSAC(n) with n = {', '.join(map(str, args.n))} at the same budget and seeds "
                  f"({out / 'stage2.yaml'}):", "", f"    {stage2_command}", "",
                  "then run this diagnostic again without --recommend-only to compare them; select the "
                  "smallest n that recovers stably.", ""]
    else:
        print(f"Stage 2: MTD3(n) and MSAC(n), n = {', '.join(map(str, args.n))}", flush=True)
        code = run_experiment(stage2, out, train, jobs=args.jobs, status_every=args.status_every)
        if code != 0:
            return code
        lines += ["## Stage 2: multi-step integration", ""] + integration(returns, _returns(stage2, out)) + [""]
    lines += ["Stages 3 (more observations: velocities, forces, history) and 4 (recurrent or model-based "
              "methods) change the task or the model; the paper takes them only when Stage 2 is not enough.", ""]
    text = "\n".join(lines)
    (out / "diagnosis.md").write_text(text)
    print(text, flush=True)
    return 0


def detection(ppo, td3, sac):
    """(inversion?, lines): PPO against TD3 and SAC; an inversion when PPO beats both with p < 0.05."""
    lines = ["| algorithm | max. average return, mean ± sd over seeds | PPO vs (t-test over seeds) |",
             "|---|---|---|", f"| PPO | {_mean_sd(ppo)} | – |"]
    verdicts = []
    for label, other in (("TD3", td3), ("SAC", sac)):
        test = student_t_test(ppo, other)
        lines.append(f"| {label} | {_mean_sd(other)} | {test.text()} |")
        ahead = _mean(ppo) > _mean(other)
        if ahead and test.significant:
            verdicts.append((True, f"PPO beats {label} significantly ({test.text()})"))
        elif ahead:
            verdicts.append((False, f"PPO is ahead of {label}, but not significantly ({test.text()})"))
        else:
            how = "significantly " if test.significant else ""
            verdicts.append((False, f"{label} is {how}ahead of PPO ({test.text()})"))
    inversion = all(v for v, _ in verdicts)
    summary = "; ".join(text for _, text in verdicts)
    lines.append("")
    if inversion:
        lines.append(f"Performance inversion: {summary}. Partial observability is suspected.")
    else:
        lines.append(f"No performance inversion: {summary}.")
    return inversion, lines


def integration(stage1, stage2):
    """Lines of the Stage 2 table and the n that recovers the most. stage1 and stage2 map labels
    (PPO, TD3, MTD3(3), ...) to the returns of their seeds."""
    ppo_mean = _mean(stage1["PPO"])
    lines = ["| algorithm | max. average return, mean ± sd | against its vanilla (t-test) | gap to PPO closed |",
             "|---|---|---|---|"]
    best = {}
    for label, values in stage2.items():
        multi, n = re.fullmatch(r"(.+)\((\d+)\)", label).groups()
        vanilla_label = next(v for v in STAGE1[1:] if multi.endswith(v))  # MTD3 -> TD3
        vanilla = stage1[vanilla_label]
        gap = ppo_mean - _mean(vanilla)
        closed = f"{100.0 * (_mean(values) - _mean(vanilla)) / gap:.0f}%" if gap > 0 else "n/a (PPO not ahead)"
        lines.append(f"| {label} | {_mean_sd(values)} | {student_t_test(vanilla, values).text()} | {closed} |")
        if multi not in best or _mean(values) > best[multi][1]:
            best[multi] = (label, _mean(values), int(n))
    lines.append("")
    overall = max(best.values(), key=lambda b: b[1])
    lines.append(f"Recovers the most: {overall[0]} ({overall[1]:.1f} against PPO's {ppo_mean:.1f}). "
                 + "; ".join(f"best n for {multi}: {b[2]}" for multi, b in best.items()) + ".")
    reached = [label for label, values in stage2.items() if _mean(values) >= ppo_mean]
    lines.append(f"Reaching PPO: {', '.join(reached)}." if reached else "None of them reaches PPO at this budget.")
    return lines


def _returns(experiment, out):
    """{algorithm label: [max. average return of each seed]} of an experiment's finished runs."""
    returns = {}
    for run in experiment.runs:
        folder = out / run.name
        if run_state(folder) != DONE:
            raise RuntimeError(f"run {run.name} did not finish; see {folder / 'train.log'}")
        returns.setdefault(registry().label(run.options), []).append(max_average_return(read_evaluations(folder)))
    return returns


def _parse_sets(items):
    sets = {}
    for item in items:
        name, eq, value = item.partition("=")
        if not eq or not name:
            raise BadInput(f"set: expected NAME=VALUE, got '{item}'")
        if name in sets:
            raise BadInput(f"set: {name} is given twice; give it once")
        try:
            sets[name] = yaml_input.load(value)
        except yaml.YAMLError as e:
            raise BadInput(f"set {name}: not valid YAML ({e})")
    return sets


def _name_part(variant):
    return re.sub(r"[^A-Za-z0-9.]+", "_", variant).strip("_") or "variant"


def _mean(values):
    return sum(values) / len(values) if values else math.nan


def _mean_sd(values):
    sd = statistics.stdev(values) if len(values) > 1 else math.nan
    return f"{_mean(values):.1f} ± {sd:.1f}"
