"""add_provenance: writes provenance.yaml into run folders that have none (written by a train tool
that predates it), from what a study records of its build elsewhere (its README, its worktree).
The file says so (`added_afterwards`: where the build was read from) and holds only what is known:
a run id, the build, the results format of config.yaml. A folder that has a provenance.yaml
already is left alone, so the tool can be run again over a tree as runs complete."""

import argparse
import re
import secrets
import sys
from pathlib import Path

import yaml

from .errors import BadInput, exit_code_of
from .results import read_config

EPILOG = """\
example:
  add_provenance results/headline/*_s[3-9] --commit abdd8bf4714af17f776fa4d34807b40faad2b047 \\
      --source "results/headline/README.md: trained by the abdd8bf worktree build"
exit codes: 0 done, 2 bad input (a folder that is not a run, a commit that is not 40 hex digits)
"""


def provenance_of(folder, commit, source):
    """The provenance.yaml content of a run folder trained by `commit` ("unknown" allowed)."""
    config = read_config(folder)
    build = {"commit": commit, "modified": False if commit != "unknown" else None,
             "id": commit[:12] if commit != "unknown" else "unknown"}
    data = {"run_id": secrets.token_hex(8), "build": build, "added_afterwards": source}
    if "format_version" in config:
        data["results_format"] = config["format_version"]
    return data


def main(argv=None):
    parser = argparse.ArgumentParser(prog="add_provenance", description=__doc__, epilog=EPILOG,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("folders", nargs="+", help="run folders (each with a config.yaml)")
    parser.add_argument("--commit", required=True,
                        help="the commit of the build that trained them (40 hex digits), or 'unknown'")
    parser.add_argument("--source", required=True, help="where the build was read from (recorded as added_afterwards)")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    return exit_code_of(lambda: add(args))


def add(args):
    if args.commit != "unknown" and not re.fullmatch(r"[0-9a-f]{40}", args.commit):
        raise BadInput(f"--commit: expected 40 hex digits or 'unknown', got {args.commit!r}")
    folders = [Path(f) for f in args.folders]
    for folder in folders:
        if not (folder / "config.yaml").is_file():
            raise BadInput(f"{folder}: not a run folder (no config.yaml)")
    added = 0
    for folder in folders:
        path = folder / "provenance.yaml"
        if path.exists():
            continue
        text = ("# Added after the run: its train tool predates provenance.yaml. The build is the study's\n"
                "# record of it (added_afterwards); what was not recorded is left out.\n")
        path.write_text(text + yaml.safe_dump(provenance_of(folder, args.commit, args.source), sort_keys=False))
        added += 1
    print(f"provenance.yaml added to {added} of {len(folders)} folder(s)")
    return 0
