#!/usr/bin/env python3
"""The ROS graph is the in-process trainer, bit for bit: the same short run through the graph and
through the train tool gives identical episodes.csv and progress.csv (all but the wall_ columns);
the bag read back with rosbag holds every topic, with no gap and no duplicate; and the graph's play
mode runs the trained policy exactly as the in-process play tool does, without learning."""
import csv
import math
import os
import re
import shutil
import subprocess
import tempfile
import unittest

import rosbag
import rospy
import rostest

RUN = {"task": "hopper", "variant": "rn", "algo": "td3", "steps": "5000", "seed": "3"}
OPTIONS = {"start_steps": 1000, "update_after": 1000, "update_every": 50, "eval_every": 1000}
TOPICS = ["/sim/observation", "/agent/observation", "/agent/action", "/sim/joint_states", "/tf", "/sim/markers",
          "/agent/episode", "/agent/evaluation"]


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    keep = [i for i, name in enumerate(rows[0]) if not name.startswith("wall_")]
    return [[row[i] for i in keep] for row in rows]


class GraphTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("graph_test")
        cls.tmp = tempfile.mkdtemp(prefix="pomdp_rl_graph_")
        cls.ros_out, cls.local_out = cls.tmp + "/ros", cls.tmp + "/in_process"
        options = "{" + ", ".join("%s: %s" % kv for kv in OPTIONS.items()) + "}"
        launch = ["roslaunch", "pomdp_rl", "experiment.launch", "out:=" + cls.ros_out, "options:=" + options]
        launch += ["%s:=%s" % kv for kv in RUN.items()]
        cls.launch = subprocess.run(launch, capture_output=True, text=True, timeout=300)
        train = ["rosrun", "pomdp_rl", "train", "--out", cls.local_out, "--quiet"]
        train += ["--%s=%s" % kv for kv in RUN.items()]
        train += ["--set=%s=%s" % kv for kv in OPTIONS.items()]
        cls.train = subprocess.run(train, capture_output=True, text=True, timeout=300)
        cls.bag = rosbag.Bag(cls.ros_out + "/run.bag")
        cls.messages = {t: [] for t in TOPICS}
        for topic, message, _ in cls.bag.read_messages():
            cls.messages[topic].append(message)

    @classmethod
    def tearDownClass(cls):
        cls.bag.close()
        shutil.rmtree(cls.tmp)

    def test_both_runs_complete(self):
        self.assertEqual(self.train.returncode, 0, self.train.stderr)
        self.assertTrue(os.path.exists(self.ros_out + "/COMPLETE"), self.launch.stdout[-3000:])
        self.assertTrue(os.path.exists(self.local_out + "/COMPLETE"))

    def test_results_are_identical_but_for_wall_clock_columns(self):
        for name in ("episodes.csv", "progress.csv"):
            ros, local = read_csv(self.ros_out + "/" + name), read_csv(self.local_out + "/" + name)
            self.assertGreater(len(local), 5 if name == "progress.csv" else 50)
            self.assertEqual(ros, local, name)
        with open(self.ros_out + "/config.yaml") as a, open(self.local_out + "/config.yaml") as b:
            self.assertEqual(a.read(), b.read())

    def test_the_bag_holds_every_topic(self):
        for topic in TOPICS:
            self.assertGreater(len(self.messages[topic]), 0, topic)
        episodes = read_csv(self.ros_out + "/episodes.csv")[1:]
        self.assertEqual(len(self.messages["/agent/episode"]), len(episodes))
        self.assertEqual(len(self.messages["/agent/evaluation"]), 5)
        self.assertEqual(len(self.messages["/sim/joint_states"]), len(self.messages["/sim/observation"]))

    def check_sequence(self, messages, first_step, what):
        """Per role: episodes 0, 1, 2, ... each with steps first_step, first_step + 1, ... in order."""
        for evaluation in (False, True):
            expected_episode, expected_step = 0, first_step
            for m in (m for m in messages if m.evaluation == evaluation):
                if m.step == first_step and (m.episode, m.step) != (expected_episode, expected_step):
                    expected_episode, expected_step = expected_episode + 1, first_step
                self.assertEqual((m.episode, m.step), (expected_episode, expected_step), what)
                expected_step += 1

    def test_episode_and_step_sequences_have_no_gap_and_no_duplicate(self):
        self.check_sequence(self.messages["/sim/observation"], 0, "sim/observation")
        self.check_sequence(self.messages["/agent/observation"], 0, "agent/observation")
        self.check_sequence(self.messages["/agent/action"], 0, "agent/action")
        train_actions = [m for m in self.messages["/agent/action"] if not m.evaluation]
        self.assertEqual(len(train_actions), 5000)  # one action per training step
        ends = [m for m in self.messages["/sim/observation"] if m.terminated or m.truncated]
        self.assertEqual(len([m for m in ends if not m.evaluation]), len(self.messages["/agent/episode"]))

    def play(self, command):
        r = subprocess.run(command, capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stdout[-3000:] + r.stderr[-3000:])
        returns = [float(x) for x in re.findall(r"episode \d+ return (-?[\d.]+), \d+ steps", r.stdout)]
        self.assertEqual(len(returns), 3, r.stdout[-3000:])
        return returns

    def test_play_mode_runs_the_trained_policy_without_learning(self):
        def contents(folder):
            return {name: open(os.path.join(folder, name), "rb").read() for name in sorted(os.listdir(folder))
                    if os.path.isfile(os.path.join(folder, name))}
        before = contents(self.ros_out + "/checkpoint"), contents(self.ros_out)
        graph = self.play(["roslaunch", "pomdp_rl", "experiment.launch", "mode:=play", "checkpoint:=" + self.ros_out,
                           "episodes:=3", "bag:=false", "out:=" + self.tmp + "/play"] +
                          ["%s:=%s" % kv for kv in RUN.items()])
        local = self.play(["rosrun", "pomdp_rl", "play", self.ros_out, "--episodes", "3"])
        self.assertEqual(graph, local)
        self.assertGreater(len(set(local)), 1)  # three different episodes, not one repeated
        self.assertEqual((contents(self.ros_out + "/checkpoint"), contents(self.ros_out)), before)

    def test_the_agent_saw_the_true_observation_plus_noise(self):
        true = {(m.evaluation, m.episode, m.step): m.observation for m in self.messages["/sim/observation"]}
        noise = []
        for m in self.messages["/agent/observation"]:
            noise += [a - b for a, b in zip(m.observation, true[(m.evaluation, m.episode, m.step)])]
        mean = sum(noise) / len(noise)
        sd = math.sqrt(sum((x - mean) ** 2 for x in noise) / len(noise))
        self.assertAlmostEqual(sd, 0.1, delta=0.002)  # rn: sigma = 0.1


if __name__ == "__main__":
    rostest.rosrun("pomdp_rl", "graph", GraphTest)
