#!/usr/bin/env python3
"""Checks every #include "pomdp_rl/<layer>/..." of the package against the layer order: a file
of a layer (its folder under src/ or include/pomdp_rl/) includes only its own layer and the
layers below it. Prints each offending line (file:line: the include and why) and exits 1, or
exits 0. Also: `check_layers.py --self-test` shows that an upward include fails the check.

    check_layers.py PACKAGE_ROOT
"""

import re
import sys
import tempfile
from pathlib import Path

# Each layer and the layers it may include (besides itself), bottom first (DESIGN.md).
TORCH_FREE = {
    "base": set(),
    "tasks": {"base"},
    "degradation": {"base"},
    "environment": {"base", "tasks", "degradation"},
    "robot": {"base", "tasks", "degradation", "environment"},
}
LEARNING = {
    "learning": {"base"},
    "agents": {"base", "learning"},
    "training": set(TORCH_FREE) | {"learning", "agents"},
}
BELOW = dict(TORCH_FREE, **LEARNING)
BELOW["ros"] = set(BELOW)  # the ROS adapters sit on every layer
BELOW["tools"] = set(BELOW)

INCLUDE = re.compile(r'^\s*#\s*include\s+"pomdp_rl/([A-Za-z_]+)/[^"]+"')


def layer_of(path, root):
    parts = path.relative_to(root).parts
    if parts[0] == "src" and len(parts) > 2:
        return parts[1]
    if parts[:2] == ("include", "pomdp_rl") and len(parts) > 3:
        return parts[2]
    return None


def violations(root):
    root = Path(root)
    found = []
    for path in sorted(p for folder in ("src", "include") for p in (root / folder).rglob("*")
                       if p.suffix in (".h", ".cpp")):
        layer = layer_of(path, root)
        if layer is None:
            continue
        if layer not in BELOW:
            found.append(f"{path.relative_to(root)}: the folder '{layer}' is no layer "
                         f"(layers: {', '.join(BELOW)})")
            continue
        for number, line in enumerate(path.read_text().splitlines(), 1):
            match = INCLUDE.match(line)
            if match and match.group(1) != layer and match.group(1) not in BELOW[layer]:
                found.append(f"{path.relative_to(root)}:{number}: {line.strip()}: the {layer} layer includes "
                             f"{match.group(1)}, which is not below it (it may include: "
                             f"{', '.join(sorted(BELOW[layer])) or 'nothing else'})")
    return found


def self_test():
    with tempfile.TemporaryDirectory() as scratch:
        root = Path(scratch)
        (root / "src" / "learning").mkdir(parents=True)
        (root / "include" / "pomdp_rl" / "base").mkdir(parents=True)
        (root / "src" / "learning" / "ok.cpp").write_text('#include "pomdp_rl/base/random.h"\n')
        (root / "include" / "pomdp_rl" / "base" / "up.h").write_text('#pragma once\n#include "pomdp_rl/tasks/task.h"\n')
        found = violations(root)
        assert len(found) == 1 and found[0].startswith("include/pomdp_rl/base/up.h:2: "), found
        assert "the base layer includes tasks" in found[0], found
    print("self-test: an upward include is reported with its file and line")
    return 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    found = violations(argv[1])
    for line in found:
        print(line)
    print(f"layers: {len(found)} include(s) against the layer order" if found else "layers: every include is in order")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
