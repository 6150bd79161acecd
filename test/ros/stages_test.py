#!/usr/bin/env python3
"""Every registered degradation stage, taken from the train tool's --describe (so a new stage is
covered without a change here):

- the graph (degradation_chain's nodelet) and the in-process chain agree bit for bit: a short TD3
  run on Hopper through each stage at its defaults writes the same progress.csv and episodes.csv
  (all but the wall_ columns) both ways, training and evaluation episodes included;
- dynamic_reconfigure offers each run-time parameter with the registry's range and accepts exactly
  the values the core accepts (a refused value leaves the old one in force, nothing is clamped);
- an unknown stage stops the nodelet and degradation_chain (exit 2), naming the registered ones."""
import csv
import math
import os
import shutil
import subprocess
import tempfile
import unittest

import bounded
import dynamic_reconfigure.client
import registered
import rospy
import rostest

RUN = {"task": "hopper", "algo": "td3", "steps": "600", "seed": "5"}
OPTIONS = {"start_steps": 200, "update_after": 200, "update_every": 50, "eval_every": 300, "eval_episodes": 2}


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    keep = [i for i, name in enumerate(rows[0]) if not name.startswith("wall_")]
    return [[row[i] for i in keep] for row in rows]


def accepted(parameter, value):
    """What the core accepts (stages.cpp's check_stage_spec): finite, in [min, max], integral for integers."""
    high = math.inf if parameter["max"] is None else parameter["max"]
    return (math.isfinite(value) and parameter["min"] <= value <= high and
            (parameter["type"] != "integer" or value == int(value)))


class EveryStage(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.registry = registered.describe()
        cls.stages = cls.registry["stages"]
        cls.tmp = tempfile.mkdtemp(prefix="pomdp_rl_stages_")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_graph_equals_in_process_for_every_stage(self):
        options = "{" + ", ".join("%s: %s" % kv for kv in OPTIONS.items()) + "}"
        for stage in [s["name"] for s in self.stages]:
            with self.subTest(stage=stage):
                ros_out, local_out = [os.path.join(self.tmp, stage + "_" + how) for how in ("ros", "local")]
                launch = ["rosrun", "pomdp_rl", "experiment", "bag:=false", "variant:=" + stage, "out:=" + ros_out,
                          "options:=" + options] + ["%s:=%s" % kv for kv in RUN.items()]
                graph = bounded.run(launch, timeout=300)
                self.assertEqual(graph.returncode, 0, graph.stdout[-2000:] + graph.stderr[-2000:])
                train = ["rosrun", "pomdp_rl", "train", "--quiet", "--variant", stage, "--out", local_out]
                train += ["--%s=%s" % kv for kv in RUN.items()] + ["--set=%s=%s" % kv for kv in OPTIONS.items()]
                local = bounded.run(train, timeout=300)
                self.assertEqual(local.returncode, 0, local.stderr)
                for name in ("progress.csv", "episodes.csv"):
                    ros_rows, local_rows = (read_csv(os.path.join(d, name)) for d in (ros_out, local_out))
                    self.assertGreater(len(local_rows), 2, name)
                    self.assertEqual(ros_rows, local_rows, "%s differs for %s" % (name, stage))

    def test_run_time_parameters_take_exactly_the_cores_values(self):
        for stage in self.stages:
            run_time = [p for p in stage["parameters"] if p["run_time"]]
            if not run_time:
                continue
            node = "reconfigure_" + stage["name"]
            process = subprocess.Popen(["rosrun", "nodelet", "nodelet", "standalone", "pomdp_rl/DegradationStage",
                                        "__name:=" + node, "_stage:=" + stage["name"],
                                        "_input_topic:=/reconfigure/in", "_output_topic:=/reconfigure/" + node],
                                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            try:
                client = dynamic_reconfigure.client.Client("/" + node, timeout=30)
                offered = {d["name"]: d for d in client.get_parameter_descriptions()}
                self.assertEqual(sorted(offered), sorted(p["name"] for p in run_time), stage["name"])
                for p in run_time:
                    high = math.inf if p["max"] is None else p["max"]
                    self.assertEqual((offered[p["name"]]["min"], offered[p["name"]]["max"]), (p["min"], high))
                    current = client.get_configuration(timeout=10)[p["name"]]
                    self.assertEqual(current, p["default"])
                    candidates = [p["min"], p["min"] - 0.5, p["min"] - 30, float("nan"), float("inf"),
                                  p["min"] + 20, p["default"]]
                    if p["max"] is not None:
                        candidates += [p["max"], p["max"] + 0.5]
                    for value in candidates:
                        got = client.update_configuration({p["name"]: value})[p["name"]]
                        expected = value if accepted(p, value) else current
                        self.assertEqual(got, expected, "%s:%s = %r" % (stage["name"], p["name"], value))
                        self.assertEqual(rospy.get_param("/%s/%s" % (node, p["name"])), expected)
                        current = expected
            finally:
                process.terminate()
                process.wait()

    def test_an_unknown_stage_is_refused_naming_the_registered_ones(self):
        allowed = ", ".join(["mdp"] + [s["name"] for s in self.stages])
        chain = bounded.run(["rosrun", "pomdp_rl", "degradation_chain", "_variant:=rv+blur", "_manager:=",
                             "__name:=unknown_stage_chain"], timeout=60)
        self.assertEqual(chain.returncode, 2, chain.stdout + chain.stderr)
        self.assertIn("variant: unknown stage 'blur' (allowed: %s)" % allowed, chain.stdout + chain.stderr)
        manager = subprocess.Popen(["rosrun", "pomdp_rl", "manager", "__name:=unknown_stage_manager"],
                                   stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        load = subprocess.Popen(["rosrun", "nodelet", "nodelet", "load", "pomdp_rl/DegradationStage",
                                 "/unknown_stage_manager", "__name:=blur_stage", "_stage:=blur"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            output, _ = manager.communicate(timeout=60)  # the nodelet's bad input ends the manager
        finally:
            load.kill()
            load.wait()
            if manager.poll() is None:
                manager.kill()
        self.assertEqual(manager.returncode, 2, output[-2000:])
        self.assertIn("stage: unknown stage 'blur' (allowed: %s)" % allowed, output)


if __name__ == "__main__":
    rospy.init_node("stages_test")
    rostest.rosrun("pomdp_rl", "stages", EveryStage)
