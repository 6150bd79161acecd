#!/usr/bin/env python3
"""Two builds' bench_update_speed in one run, taking turns, so that both see the same machine.

Each round runs the BEFORE binary, then the AFTER binary, each for one interleaved round of its
own (each agent next to the products alone of its step, and plain PyTorch's TD3 step), and reads
their "round" lines. Prints every round, then the medians and bests: gradient steps per second,
the share of the products alone, and TD3 against PyTorch. Run it on a quiet machine.

Usage: bench/update_speed_before_after.py BEFORE AFTER [--rounds N] [--updates N] [--agents ...]
  BEFORE, AFTER: bench_update_speed binaries (e.g. a worktree's devel/lib/pomdp_rl/bench_update_speed)
"""
import argparse
import re
import statistics
import subprocess
import sys

ROUND = re.compile(r"^round \d+ (\S+): (\d+) steps/s, products alone (\d+)")
PYTORCH = re.compile(r"^round \d+ pytorch td3: (-?\d+) steps/s")


def one_round(binary, agents, updates):
    """{agent: (steps/s, products alone)} and PyTorch's steps/s (None without td3)."""
    command = [binary, "--agents", *agents, "--rounds", "1", "--updates", str(updates)]
    out = subprocess.run(command, check=True, capture_output=True, text=True).stdout
    rates, pytorch = {}, None
    for line in out.splitlines():
        if m := ROUND.match(line):
            rates[m.group(1)] = (float(m.group(2)), float(m.group(3)))
        elif m := PYTORCH.match(line):
            pytorch = float(m.group(1))
    return rates, pytorch


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("before", help="the bench_update_speed binary of the build before")
    parser.add_argument("after", help="the bench_update_speed binary of the build after")
    parser.add_argument("--rounds", type=int, default=3, help="rounds, each both builds in turn (default 3)")
    parser.add_argument("--updates", type=int, default=20, help="update() calls per measurement (default 20)")
    parser.add_argument("--agents", nargs="+", default=["td3", "sac"], help="agents (default td3 sac)")
    args = parser.parse_args()
    if args.rounds < 1:
        sys.exit("update_speed_before_after: --rounds must be >= 1")
    builds = {"before": args.before, "after": args.after}
    rates = {b: {a: [] for a in args.agents} for b in builds}
    shares = {b: {a: [] for a in args.agents} for b in builds}
    pytorch = []
    for r in range(1, args.rounds + 1):
        for build, binary in builds.items():
            got, torch_rate = one_round(binary, args.agents, args.updates)
            for agent in args.agents:
                if agent not in got:
                    sys.exit(f"update_speed_before_after: {binary} printed no round of {agent}")
                steps, products = got[agent]
                rates[build][agent].append(steps)
                shares[build][agent].append(steps / products)
                print(f"round {r} {build} {agent}: {steps:.0f} steps/s, {100 * steps / products:.0f}% of its "
                      f"products alone ({products:.0f})", flush=True)
            if torch_rate is not None and torch_rate > 0:
                pytorch.append(torch_rate)
                print(f"round {r} pytorch td3: {torch_rate:.0f} steps/s", flush=True)
    torch_median = statistics.median(pytorch) if pytorch else None
    print("\n| build | agent | steps/s median | best | share of products alone, median | best | TD3 against PyTorch |")
    print("|---|---|---:|---:|---:|---:|---:|")
    for build in builds:
        for agent in args.agents:
            v, s = rates[build][agent], shares[build][agent]
            versus = f"{statistics.median(v) / torch_median:.2f}x" if agent == "td3" and torch_median else ""
            print(f"| {build} | {agent} | {statistics.median(v):.0f} | {max(v):.0f} | {100 * statistics.median(s):.0f}% | "
                  f"{100 * max(s):.0f}% | {versus} |")
    if pytorch:
        print(f"\nPyTorch's TD3 step: median {torch_median:.0f}, best {max(pytorch):.0f} steps/s "
              f"({len(pytorch)} runs, each beside one build's round)")


if __name__ == "__main__":
    main()
