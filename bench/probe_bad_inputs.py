#!/usr/bin/python3
"""probe_bad_inputs: bad values thrown at the train tool through every way it takes settings, as a
hostile user would, each expected to be refused with exit 2, naming the field, writing nothing.

Usage: bench/probe_bad_inputs.py TRAIN [--verbose]

The inputs come from the tool's own registry (train --describe): every numeric option gets
non-finite, hex, padded, overflowing and non-numeric values, and every option an empty one,
through the command line (--set), a --config file and, for the stage parameters, the variant
spec and a variant file; then duplicate keys, unknown keys, a setting given twice, bad task,
algorithm, variant and reward names, and bad folders. Prints one line per input that was not
refused right and a total: "N bad inputs: R refused right, W wrong". Exit 0 when none is wrong.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

BAD_NUMBERS = ["nan", "inf", "-inf", ".inf", "0x10", " 5", "5 ", "1e999", "abc", "5abc", "[1]"]
# The fields of a run that are checked as an option of the given name.
QUICK = ["--task", "inverted_pendulum", "--steps", "200", "--quiet"]


def describe(train):
    return json.loads(subprocess.run([train, "--describe"], capture_output=True, text=True, check=True).stdout)


def cases(registry, scratch):
    """(what, arguments, the field the refusal must name) for each bad input."""
    numeric = [o for o in registry["options"] if o["type"] in ("integer", "real")]
    for option in numeric:
        name = option["name"]
        algo = option["algorithms"][0]
        for value in BAD_NUMBERS:
            yield f"--set {name}={value!r}", QUICK + ["--algo", algo, "--set", f"{name}={value}"], name
        for value in ("nan", ".inf", "0x10", "abc"):
            path = os.path.join(scratch, f"{name}_{len(value)}.yaml")
            with open(path, "w") as f:
                f.write(f"algo: {algo}\n{name}: {value}\n")
            yield f"--config {{{name}: {value}}}", QUICK + ["--config", path], name
        if option.get("flag"):
            for value in ("nan", "0x10", " 5", "1e999"):
                yield f"{option['flag']} {value!r}", QUICK + ["--algo", algo, option["flag"], value], name
    for stage in registry["stages"]:
        for parameter in stage.get("parameters", []):
            pname = parameter["name"] if isinstance(parameter, dict) else parameter
            for value in ("nan", "inf", "0x10", "-1e999", "abc"):
                spec = f"{stage['name']}:{pname}={value}"
                yield f"--variant {spec}", QUICK + ["--variant", spec], pname
    for value in ("yes", "1", "True ", ""):
        yield f"--set automatic_alpha={value!r}", QUICK + ["--algo", "sac", "--set", f"automatic_alpha={value}"], \
            "automatic_alpha"
    for value in ("[256, 256", "[0, 5]", "[1e8, 1e8]", "[-4]", "[nan]", "[]", "256"):
        yield f"--set hidden={value!r}", QUICK + ["--set", f"hidden={value}"], "hidden"
    names = {"task": "tsak", "algo": "td4", "variant": "rv+nope", "reward": "avg:0"}
    for field, value in names.items():
        yield f"--{field} {value}", QUICK + [f"--{field}", value], field
    for key in ("steps", "algo", "seed"):
        path = os.path.join(scratch, f"twice_{key}.yaml")
        with open(path, "w") as f:
            f.write({"steps": "steps: 600\nsteps: 999999\n", "algo": "algo: td3\nalgo: sac\n",
                     "seed": "seed: 1\nseed: 2\n"}[key])
        yield f"--config with two {key}: keys", QUICK[:2] + ["--quiet", "--config", path], key
    path = os.path.join(scratch, "unknown.yaml")
    with open(path, "w") as f:
        f.write("sgima: 0.5\n")
    yield "--config with an unknown key", QUICK + ["--config", path], "sgima"
    yield "--set task=walker2d beside --task", QUICK + ["--set", "task=walker2d"], "task"
    yield "--steps beside --set steps", QUICK + ["--set", "steps=300"], "steps"
    yield "--out /", QUICK + ["--out", "/"], "out"
    yield "--out of 300 characters", QUICK + ["--out", os.path.join(scratch, "x" * 300)], "out"
    yield "model_path a folder", QUICK + ["--set", f"model_path={scratch}"], "model_path"
    yield "model_path /dev/zero", QUICK + ["--set", "model_path=/dev/zero"], "model_path"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("train", help="the train tool")
    parser.add_argument("--verbose", action="store_true", help="a line for every input, right ones too")
    args = parser.parse_args()
    registry = describe(args.train)
    right = wrong = 0
    with tempfile.TemporaryDirectory(prefix="pomdp_rl_probe_") as scratch:
        for n, (what, arguments, field) in enumerate(cases(registry, scratch)):
            out = os.path.join(scratch, f"run_{n}")
            has_out = "--out" in arguments
            command = [args.train] + arguments + ([] if has_out else ["--out", out])
            r = subprocess.run(command, capture_output=True, text=True, timeout=120)
            message = (r.stderr or r.stdout).strip().splitlines()
            last = message[-1] if message else ""
            written = not has_out and os.path.exists(out)
            ok = r.returncode == 2 and field in (r.stderr + r.stdout) and not written
            right += ok
            wrong += not ok
            if not ok or args.verbose:
                verdict = "right" if ok else "WRONG"
                extra = " (a folder was written)" if written else ""
                print(f"{verdict}: {what}: exit {r.returncode}{extra}: {last[:160]}")
    print(f"{right + wrong} bad inputs: {right} refused right, {wrong} wrong")
    return 0 if wrong == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
