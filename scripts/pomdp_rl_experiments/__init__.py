"""Experiments of pomdp_rl: experiment files expanded into runs of the train tool, the sweep
runner (local processes or a Slurm job array), the report in the layout of the paper's tables,
and the staged diagnostic for partial observability.

The command-line entry points are scripts/sweep, scripts/report and scripts/diagnose.
"""
