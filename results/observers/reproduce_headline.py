#!/usr/bin/python3
"""Trains a headline run's config for its first STEPS steps with a given train tool and compares
progress.csv (but the wall_ columns) and episodes.csv (the episodes ended by then) with the
headline run's own rows, byte for byte."""
import csv, io, subprocess, sys, pathlib, shutil, yaml
train, headline, out, steps = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3]), int(sys.argv[4])
config = yaml.safe_load(open(headline / "config.yaml"))
config.pop("format_version", None)
config["steps"] = steps
out.parent.mkdir(parents=True, exist_ok=True)
shutil.rmtree(out, ignore_errors=True)
cfg = out.parent / (out.name + ".yaml")
yaml.safe_dump(config, open(cfg, "w"))
r = subprocess.run([train, "--config", str(cfg), "--out", str(out), "--quiet"], capture_output=True, text=True)
assert r.returncode == 0, r.stderr

def rows(path, keep):
    lines = open(path).read().splitlines()
    header = lines[0].split(",")
    cols = [i for i, c in enumerate(header) if not c.startswith("wall_")]
    return [",".join(f.split(",")[i] for i in cols) for f in lines if keep(f, header)]

progress_new = rows(out / "progress.csv", lambda f, h: True)
progress_old = rows(headline / "progress.csv", lambda f, h: f == ",".join(h) or int(f.split(",")[0]) <= steps)
end = lambda f, h: f == ",".join(h) or int(f.split(",")[0]) <= steps
episodes_new = rows(out / "episodes.csv", end)
episodes_old = rows(headline / "episodes.csv", end)
same_p = progress_new == progress_old
same_e = episodes_new == episodes_old
print(f"{headline.name}: progress rows {len(progress_new)-1} {'identical' if same_p else 'DIFFER'}, "
      f"episodes {len(episodes_new)-1} {'identical' if same_e else 'DIFFER'}")
if not same_p:
    for a, b in zip(progress_new, progress_old):
        if a != b: print("  new", a[:200], "\n  old", b[:200]); break
if not same_e:
    for a, b in zip(episodes_new, episodes_old):
        if a != b: print("  new", a, "\n  old", b); break
