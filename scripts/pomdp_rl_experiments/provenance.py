"""Which build trained each run: the run folder's provenance.yaml (the train tool writes it), and
the builds of a results tree and of each cell. A study is meant to be one build; a cell whose
seeds come from two builds compares programs, not only seeds, so the report names it.

provenance.yaml is a map; what is read here:
  build: {id: ..., commit: ..., modified: ...}  the run's build; equal ids are one build
  resumes: [{build: ..., step: ..., utc: ...}]  each resume and the build that did it
  added_afterwards: "..."                       present when the file was written later than the run
A folder without the file, or with one that gives no build id, is of unknown build: the report
says so and goes on.
"""

from dataclasses import dataclass
from pathlib import Path

import yaml

FILE = "provenance.yaml"
NO_FILE = f"build unknown (no {FILE})"


@dataclass(frozen=True)
class Provenance:
    build: str = None  # build.id; None when unknown
    commit: str = ""
    modified: object = None  # True, False, or None when not said
    resumed_by: tuple = ()  # the build ids of resumes by another build than `build`
    added_afterwards: str = None  # the note of a file written after the run, else None
    problem: str = NO_FILE  # why the build is unknown; None when it is known

    @property
    def builds(self):
        """Every build that trained part of the run: its own and its resumes'."""
        return ({self.build} if self.build else set()) | set(self.resumed_by)

    @property
    def mixed(self):
        return bool(self.resumed_by)


def read_provenance(folder):
    """The Provenance of a run folder; never raises: a missing or unusable file gives an unknown
    build whose problem says why."""
    path = Path(folder) / FILE
    if not path.is_file():
        return Provenance()
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as e:
        return Provenance(problem=f"build unknown ({FILE} unreadable: {e})")
    if not isinstance(data, dict):
        return Provenance(problem=f"build unknown ({FILE} is not a map)")
    build = data.get("build") if isinstance(data.get("build"), dict) else {}
    added = data.get("added_afterwards")
    added = None if added is None else str(added)
    build_id = build.get("id")
    if not build_id:
        return Provenance(added_afterwards=added, problem=f"build unknown ({FILE} gives no build.id)")
    build_id = str(build_id)
    resumes = data.get("resumes") if isinstance(data.get("resumes"), list) else []
    others = sorted({str(r["build"]) for r in resumes if isinstance(r, dict) and r.get("build")} - {build_id})
    return Provenance(build_id, str(build.get("commit", "")), build.get("modified"), tuple(others), added, None)


@dataclass(frozen=True)
class CellBuilds:
    """The builds of one cell's runs."""
    runs: dict  # build id: number of the cell's runs of that build (a run counts under build.id)
    all_builds: tuple  # every build that trained part of a run of the cell, resumes included
    unknown: tuple  # names of the cell's runs of unknown build
    resumed: tuple  # names of the cell's runs resumed by another build

    @property
    def mixed(self):
        return len(self.all_builds) > 1

    @property
    def mark(self):
        """What the cell tables say of the cell's build."""
        parts = []
        if self.mixed:
            parts.append("mixed builds")
        if self.unknown:
            parts.append(f"unknown build ({len(self.unknown)} run{'s' if len(self.unknown) > 1 else ''} "
                         f"without a build id)")
        return ", ".join(parts) or "one build"

    def text(self):
        """build id (runs), ...; and each resume by another build."""
        text = ", ".join(f"{b} ({n} run{'s' if n > 1 else ''})" for b, n in self.runs.items()) or "–"
        if self.resumed:
            text += "; resumed by another build: " + ", ".join(self.resumed)
        return text


def cell_builds(cell):
    """The CellBuilds of a cell (its runs' provenance)."""
    runs, everything, unknown, resumed = {}, set(), [], []
    for run in cell.runs:
        p = run.provenance
        if p.build is None:
            unknown.append(run.name)
        else:
            runs[p.build] = runs.get(p.build, 0) + 1
        everything |= p.builds
        if p.mixed:
            resumed.append(run.name)
    return CellBuilds(dict(sorted(runs.items())), tuple(sorted(everything)), tuple(unknown), tuple(resumed))


def builds_section(runs, cells):
    """report.md's lines on the builds of the tree: each build with its runs, the runs of unknown
    build and those whose provenance was added afterwards, a warning per cell of mixed builds, and
    the table of every cell's builds."""
    by_build = {}
    for run in runs:
        by_build.setdefault(run.provenance.build, []).append(run)
    lines = ["## Builds", "",
             f"The build of each run, from its {FILE} (build.id: equal ids are one build, the commit's first 12 "
             "digits with a hash of the uncommitted changes when there were any). A study is meant to be one "
             "build; a cell whose runs come from two (or a run resumed by another build than the one that "
             "started it) compares programs as well as seeds. cells.csv: builds, build_mark.", "",
             "| build | commit | modified | runs |", "|---|---|---|---:|"]
    for build in sorted(b for b in by_build if b is not None):
        first = by_build[build][0].provenance
        modified = {True: "yes", False: "no"}.get(first.modified, "not said")
        lines.append(f"| {build} | {first.commit or '–'} | {modified} | {len(by_build[build])} |")
    if None in by_build:
        lines.append(f"| unknown | – | – | {len(by_build[None])} |")
    lines.append("")
    unknown = {}
    for r in runs:
        if r.provenance.build is None:
            unknown.setdefault(r.provenance.problem, []).append(r.name)
    for problem, names in unknown.items():  # e.g. "build unknown (no provenance.yaml) (3): a, b, c."
        lines += [f"{problem[0].upper()}{problem[1:]} ({len(names)}): {', '.join(names)}.", ""]
    added = {}
    for r in runs:
        if r.provenance.added_afterwards is not None:
            added.setdefault(r.provenance.added_afterwards, []).append(r.name)
    for note, names in added.items():  # one line per note: a study's files share one
        lines += [f"Provenance added afterwards ({len(names)}; its note: \"{note.strip()}\"): {', '.join(names)}.", ""]
    resumed = [r for r in runs if r.provenance.mixed]
    if resumed:
        lines += [f"Resumed by another build ({len(resumed)}): " + ", ".join(
            f"{r.name} (built by {r.provenance.build}, resumed by {', '.join(r.provenance.resumed_by)})"
            for r in resumed) + ".", ""]
    found = [(c, cell_builds(c)) for c in cells]
    for c, b in found:
        if b.mixed:
            lines += [f"**Warning:** cell {c.task} {c.variant} {c.label} mixes builds {', '.join(b.all_builds)} "
                      f"({b.text()}).", ""]
    lines += ["| task | variant | algorithm | runs | builds | mark |", "|---|---|---|---:|---|---|"]
    for c, b in found:
        lines.append(f"| {c.task} | {c.variant} | {c.label} | {len(c.runs)} | {b.text()} | {b.mark} |")
    return lines + [""]


def tree_builds(out):
    """{build: [run names]} of every run folder (a folder with a config.yaml) under a results tree,
    a run under each build that trained part of it; a run of unknown build under its problem
    ("build unknown (no provenance.yaml)")."""
    builds = {}
    out = Path(out)
    if not out.is_dir():
        return builds
    for folder in sorted(p for p in out.iterdir() if (p / "config.yaml").is_file()):
        provenance = read_provenance(folder)
        for build in sorted(provenance.builds) or [provenance.problem]:
            builds.setdefault(build, []).append(folder.name)
    return builds
