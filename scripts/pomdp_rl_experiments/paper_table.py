"""The paper's figures: its table of maximum average returns (data/paper_table3_max_avg_return.csv,
2.5M steps, 3 seeds), and the proportions and verdicts it reports in its other tables."""

import csv
from functools import lru_cache
from pathlib import Path

from .errors import BadInput
from .registry import registry

PAPER_TABLE = Path(__file__).resolve().parents[2] / "data" / "paper_table3_max_avg_return.csv"

# Its table "Proportion of POMDPs that n > 1 outperforms n = 1" (16 POMDPs); n = 5 of MSAC there
# is 16/16, while its Table of returns gives 15/16 (Hopper P-RV): the report quotes both.
N_SWEEP_PROPORTIONS = {"MTD3(2)": "11/16", "MTD3(3)": "13/16", "MTD3(4)": "13/16", "MTD3(5)": "14/16",
                       "MSAC(2)": "14/16", "MSAC(3)": "13/16", "MSAC(4)": "14/16", "MSAC(5)": "16/16"}

# Its table "Performance comparison summary on accumulated reward" (16 POMDPs): ratio, t-test.
ACCUMULATED_REWARD = {
    ("TD3", "TD3+avg(5)"): ("6/16", "t(30)=-0.05; p=9.6e-01"),
    ("SAC", "SAC+avg(5)"): ("5/16", "t(30)=0.43; p=6.7e-01"),
    ("MTD3(5)", "TD3+avg(5)"): ("2/16", "t(30)=2.39; p=2.3e-02"),
    ("MSAC(5)", "SAC+avg(5)"): ("0/16", "t(30)=4.41; p=1.2e-04"),
    ("MTD3(5)", "MTD3(5)+avg(5)"): ("5/16", "t(30)=0.70; p=4.9e-01"),
    ("MSAC(5)", "MSAC(5)+avg(5)"): ("4/16", "t(30)=1.11; p=2.7e-01"),
    ("TD3", "TD3+sum(5)"): ("6/16", "t(30)=0.12; p=9.0e-01"),
    ("SAC", "SAC+sum(5)"): ("14/16", "t(30)=-1.36; p=1.9e-01"),
    ("MTD3(5)", "TD3+sum(5)"): ("1/16", "t(30)=2.67; p=1.2e-02"),
    ("MSAC(5)", "SAC+sum(5)"): ("0/16", "t(30)=2.75; p=1.0e-02"),
    ("MTD3(5)", "MTD3(5)+sum(5)"): ("10/16", "t(30)=0.23; p=8.2e-01"),
    ("MSAC(5)", "MSAC(5)+sum(5)"): ("5/16", "t(30)=0.71; p=4.8e-01"),
}

# Its summary of hypotheses validation: True supported, False rejected.
VERDICTS = {"H1": True, "H2(1)": True, "H2(2)": False, "H3": False, "H4(1)": False, "H4(2)": True}


def load_paper_table(path=PAPER_TABLE):
    """{(task, version, algorithm label): return}, e.g. ("hopper", "P-RN", "MTD3(5)") -> 1579.21."""
    by_title = {registry().task_title(task): task for task in registry().tasks}
    table = {}
    try:
        with open(path, newline="") as f:
            for row in csv.DictReader(f):
                task = by_title[row.pop("task")]
                version = row.pop("version")
                for label, value in row.items():
                    table[(task, version, label)] = float(value)
    except (OSError, KeyError, ValueError) as e:
        raise BadInput(f"{path}: cannot read the paper's table ({e})")
    return table


@lru_cache(maxsize=None)
def paper_order(path=PAPER_TABLE):
    """(versions, columns) of the paper's table, in its order: MDP, P-FLK, ...; PPO, TD3, ..."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        raise BadInput(f"{path}: cannot read the paper's table ({e})")
    return list(dict.fromkeys(row[1] for row in rows[1:])), rows[0][2:]
