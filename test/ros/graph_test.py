#!/usr/bin/env python3
"""The ROS graph is the in-process trainer, bit for bit: the same short run through the graph and
through the train tool gives identical episodes.csv and progress.csv (all but the wall_ columns);
the bag read back with rosbag holds every topic, with no gap and no duplicate; and the graph's play
mode runs the trained policy exactly as the in-process play tool does, without learning.

Nothing outside a run corrupts it: the experiment wrapper's exit code says what the run did (and
an unknown argument or a bad value is refused before anything is written), a run
starts from its own parameters only (none left by an earlier launch on the same roscore), a
second publisher on a lockstep topic stops the run naming it, and a stage process of a killed
degradation_chain dies with it."""
import csv
import importlib.machinery
import importlib.util
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import bounded
import rosbag
import rospy
import rostest
import yaml

from dynamic_reconfigure.msg import Config, DoubleParameter
from dynamic_reconfigure.srv import Reconfigure
from pomdp_rl.msg import Action, Observation
from pomdp_rl.srv import Reset

RUN = {"task": "hopper", "variant": "rn", "algo": "td3", "steps": "5000", "seed": "3"}
OPTIONS = {"start_steps": 1000, "update_after": 1000, "update_every": 50, "eval_every": 1000}
TOPICS = ["/sim/observation", "/agent/observation", "/agent/action", "/sim/joint_states", "/tf", "/tf_static", "/sim/markers",
          "/agent/episode", "/agent/evaluation", "/clock"]


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    keep = [i for i, name in enumerate(rows[0]) if not name.startswith("wall_")]
    return [[row[i] for i in keep] for row in rows]


class GraphTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="pomdp_rl_graph_")
        cls.ros_out, cls.local_out = cls.tmp + "/ros", cls.tmp + "/in_process"
        options = "{" + ", ".join("%s: %s" % kv for kv in OPTIONS.items()) + "}"
        launch = ["rosrun", "pomdp_rl", "experiment", "out:=" + cls.ros_out, "options:=" + options]
        launch += ["%s:=%s" % kv for kv in RUN.items()]
        cls.launch = bounded.run(launch, timeout=300)
        train = ["rosrun", "pomdp_rl", "train", "--out", cls.local_out, "--quiet"]
        train += ["--%s=%s" % kv for kv in RUN.items()]
        train += ["--set=%s=%s" % kv for kv in OPTIONS.items()]
        cls.train = bounded.run(train, timeout=300)
        cls.bag = rosbag.Bag(cls.ros_out + "/run.bag")
        cls.messages = {t: [] for t in TOPICS}
        for topic, message, _ in cls.bag.read_messages():
            cls.messages[topic].append(message)

    @classmethod
    def tearDownClass(cls):
        cls.bag.close()
        shutil.rmtree(cls.tmp)

    def test_both_runs_complete(self):
        self.assertEqual(self.launch.returncode, 0, self.launch.stdout[-3000:])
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

    def test_the_bag_is_in_simulation_time(self):
        # One clock for the run: every simulated tick (a step or a reset, training or evaluation)
        # advances it by dt, and every message is recorded at its simulation time.
        dt = 0.008
        times = [(t.to_sec(), m.header.stamp.to_sec()) for _, m, t in self.bag.read_messages(topics=["/sim/observation"])]
        self.assertEqual([a for a, _ in times], [b for _, b in times])
        steps = [b - a for (a, _), (b, _) in zip(times, times[1:])]
        self.assertAlmostEqual(min(steps), dt, places=6)
        self.assertAlmostEqual(max(steps), dt, places=6)
        self.assertAlmostEqual(times[-1][0] - times[0][0], (len(times) - 1) * dt, delta=1e-6)
        # /tf_static is latched: recorded once, before the first step (a bag's times are > 0)
        static = [t.to_sec() for _, _, t in self.bag.read_messages(topics=["/tf_static"])]
        self.assertEqual(len(static), 1)
        self.assertLessEqual(static[0], times[0][0])
        self.assertEqual(len(self.messages["/clock"]), len(times))
        # Replayed with --clock at rate 1, two seconds of the bag take two seconds.
        start = time.monotonic()
        bounded.run(["rosbag", "play", "--clock", "--quiet", "-u", "2", self.ros_out + "/run.bag"], timeout=60, check=True)
        self.assertGreater(time.monotonic() - start, 1.9)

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
        r = bounded.run(command, timeout=120)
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


def experiment_script():
    """scripts/experiment as a module (it has no .py suffix)."""
    scripts = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts")
    if scripts not in sys.path:
        sys.path.insert(0, scripts)  # where its package, pomdp_rl_experiments, is
    path = os.path.join(scripts, "experiment")
    loader = importlib.machinery.SourceFileLoader("experiment_script", path)
    module = importlib.util.module_from_spec(importlib.util.spec_from_loader(loader.name, loader))
    loader.exec_module(module)
    return module


class GraphHardeningTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="pomdp_rl_hardening_")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def experiment(self, *arguments, timeout=120):
        return bounded.run(["rosrun", "pomdp_rl", "experiment", "bag:=false"] + list(arguments), timeout=timeout)

    def test_a_refused_value_exits_2_naming_it_and_writes_nothing(self):
        # Checked by the train tool before roslaunch starts: no results folder, no empty bag.
        for argument, message in (("variant:=bogus", "unknown stage 'bogus'"),
                                  ("task:=hoper", "task: unknown task 'hoper' (allowed: ant,"),
                                  ("options:={batch_size: 0}", "batch_size: must be >= 1, got 0"),
                                  ("mode:=fly", "mode: 'fly'; allowed: train, play, random"),
                                  ("manager:=", "manager: '' is not a node name"),
                                  ("variant:=rn:sigma=0.1,sigma=0.2", "rn:sigma is given twice"),
                                  ("seed:=18446744073709551616", "must be an integer in [0, 2^64 - 1")):
            out = self.tmp + "/refused"
            r = self.experiment("bag:=true", argument, "steps:=20", "out:=" + out)
            self.assertEqual(r.returncode, 2, argument + r.stdout[-3000:] + r.stderr[-3000:])
            self.assertIn("experiment: ", r.stderr)
            self.assertIn(message, r.stderr, argument)
            self.assertFalse(os.path.exists(out), argument)
        r = self.experiment("task:=walker2d", "steps:=20")  # a training run without its folder
        self.assertEqual(r.returncode, 2, r.stdout[-3000:] + r.stderr[-3000:])
        self.assertIn("experiment: out: a training run needs its results folder", r.stderr)

    def test_an_unknown_argument_exits_2_naming_it_and_writes_nothing(self):
        # roslaunch ignores an argument its file lacks: a typo would run the default experiment.
        out = self.tmp + "/typo"
        r = self.experiment("tsak:=walker2d", "steps:=20", "out:=" + out)
        self.assertEqual(r.returncode, 2, r.stdout[-3000:] + r.stderr[-3000:])
        self.assertIn("experiment: unknown argument 'tsak' (known: task, variant, observer, algo, n, steps,", r.stderr)
        self.assertFalse(os.path.exists(out))

    def test_every_launch_argument_has_a_doc_and_a_real_default(self):
        # roslaunch lists an argument with an empty default as required and one without a doc
        # string as undocumented. Only the file a launch is about has no default.
        required = {"replay.launch": ["bag"], "policy.launch": ["policy"], "drive.launch": ["policy"]}
        launch_dir = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "launch")
        launches = sorted(f for f in os.listdir(launch_dir) if f.endswith(".launch"))
        self.assertIn("experiment.launch", launches)
        for launch in launches:
            r = subprocess.run(["roslaunch", "--ros-args", os.path.join(launch_dir, launch)],
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertNotIn("undocumented", r.stdout, launch)
            listed = r.stdout.split("Optional Arguments:")[0]
            names = re.findall(r"^  ([a-z_]+):", listed, re.M) if "Required Arguments" in listed else []
            self.assertEqual(names, required.get(launch, []), launch)
        r = subprocess.run(["roslaunch", "--ros-args", os.path.join(launch_dir, "experiment.launch")],
                           capture_output=True, text=True)
        self.assertIn('n (default "default"): multi-step n', r.stdout)

    def test_a_record_list_naming_an_unknown_topic_stops_the_run_naming_it(self):
        r = self.experiment("bag:=true", "mode:=random", "steps:=200", "record:=sim/observation, sim/bogus",
                            "out:=" + self.tmp + "/bad_record")
        self.assertEqual(r.returncode, 2, r.stdout[-3000:])
        self.assertIn("record: unknown topic 'sim/bogus'; known: sim/observation, agent/observation", r.stdout)
        self.assertFalse(os.path.exists(self.tmp + "/bad_record/run.bag"))

    def test_a_refusal_stays_bad_input_when_roslaunch_stops_the_refusing_process_first(self):
        # The order of a run seen once: the logger refuses in the manager, whose shutdown makes
        # the agent's loader die (255, a required node), and roslaunch then kills the manager
        # before its exit code 2 is reported.
        output = ["[ERROR] [1.8]: logger: record: unknown topic 'sim/bogus'; known: sim/observation\n",
                  "pomdp_rl graph exit code 2\n",
                  "[FATAL] [1.9]: Failed to load nodelet '/agent` of type `pomdp_rl/Agent` to manager\n",
                  "REQUIRED process [agent-4] has died!\n",
                  "process has died [pid 4222, exit code 255, cmd /usr/lib/nodelet/nodelet load].\n",
                  "[pomdp_rl_manager-1] killing on exit\n"]
        verdicts = {}
        for name, lines in (("as run", output), ("without the refusal's line", output[:1] + output[2:])):
            reading = experiment_script().OutputReading()
            for line in lines:
                reading.read(line)
            verdicts[name] = reading.verdict({"mode": "random"}, 0)
        self.assertEqual(verdicts, {"as run": 2, "without the refusal's line": 1})

    def test_the_bag_holds_the_record_list_only(self):
        out = self.tmp + "/recorded"
        r = self.experiment("bag:=true", "mode:=random", "steps:=300", "record:=/agent/observation agent/action /clock",
                            "out:=" + out)
        self.assertEqual(r.returncode, 0, r.stdout[-3000:])
        with rosbag.Bag(out + "/run.bag") as bag:
            counts = {t: i.message_count for t, i in bag.get_type_and_topic_info().topics.items()}
        self.assertEqual(set(counts), {"/agent/observation", "/agent/action", "/clock"})
        self.assertEqual(counts["/agent/action"], 300)
        self.assertEqual(counts["/agent/observation"], counts["/clock"])

    def test_record_every_keeps_every_nth_training_episode_whole_and_every_evaluation(self):
        out = self.tmp + "/decimated"
        r = self.experiment("bag:=true", "steps:=1500", "record_every:=3", "out:=" + out,
                            "options:={start_steps: 1000, update_after: 1000, eval_every: 500, eval_episodes: 2}")
        self.assertEqual(r.returncode, 0, r.stdout[-3000:])
        messages = {}
        with rosbag.Bag(out + "/run.bag") as bag:
            for topic, message, _ in bag.read_messages():
                messages.setdefault(topic, []).append(message)
        lengths = {s.episode: s.length for s in messages["/agent/episode"]}  # summaries: all of them
        self.assertGreater(len(lengths), 9)
        steps = {}
        for m in messages["/sim/observation"]:
            steps.setdefault((m.evaluation, m.episode), []).append(m.step)
        training = sorted(e for evaluation, e in steps if not evaluation)
        self.assertTrue(all(e % 3 == 0 for e in training), training)
        self.assertEqual([e for e in training if e in lengths], [e for e in sorted(lengths) if e % 3 == 0])
        for e in training:  # whole: from the reset to the last step (the run's last episode may be cut)
            expected = lengths.get(e, len(steps[(False, e)]) - 1) + 1
            self.assertEqual(steps[(False, e)], list(range(expected)), "training episode %d" % e)
        self.assertEqual(sorted(e for evaluation, e in steps if evaluation), list(range(6)))  # 3 x 2 episodes
        # Every topic records the same steps: the sim/observation's stamps.
        stamps = sorted(m.header.stamp for m in messages["/sim/observation"])
        self.assertEqual(sorted(m.header.stamp for m in messages["/sim/joint_states"]), stamps)
        self.assertEqual(sorted(m.clock for m in messages["/clock"]), stamps)
        self.assertEqual(sorted(m.header.stamp for m in messages["/agent/observation"]), stamps)
        self.assertTrue(set(m.header.stamp for m in messages["/agent/action"]) <= set(stamps))
        self.assertEqual(len(messages["/agent/evaluation"]), 3)

    def test_the_summaries_in_the_bag_are_the_csv_rows_in_both_process_layouts(self):
        # With every node its own process the run's end stops the graph while the last summary
        # may still be on its way to the logger: the agent waits for logger/summaries.
        for layout in ("false", "true"):
            out = self.tmp + "/summaries_separate_" + layout
            r = self.experiment("bag:=true", "separate_processes:=" + layout, "steps:=1500", "out:=" + out,
                                "options:={start_steps: 500, update_after: 500, eval_every: 500, eval_episodes: 1}")
            self.assertEqual(r.returncode, 0, r.stdout[-3000:])
            messages = {}
            with rosbag.Bag(out + "/run.bag") as bag:
                for topic, message, _ in bag.read_messages(topics=["/agent/episode", "/agent/evaluation"]):
                    messages.setdefault(topic, []).append(message)
            progress = read_csv(out + "/progress.csv")[1:]
            episodes = read_csv(out + "/episodes.csv")[1:]
            self.assertEqual(len(progress), 3, layout)
            self.assertEqual([(m.step, "%g" % m.return_mean) for m in messages["/agent/evaluation"]],
                             [(int(row[0]), row[1]) for row in progress], layout)
            self.assertEqual([(m.end_step, m.episode, m.length) for m in messages["/agent/episode"]],
                             [(int(row[0]), int(row[1]), int(row[2])) for row in episodes], layout)

    def test_a_record_every_below_one_stops_the_run_naming_it(self):
        r = self.experiment("bag:=true", "mode:=random", "steps:=200", "record_every:=0", "out:=" + self.tmp + "/bad_every")
        self.assertEqual(r.returncode, 2, r.stdout[-3000:])
        self.assertIn("record_every: must be an integer >= 1 (1: every episode), got 0", r.stdout)

    def test_a_run_starts_from_its_own_parameters_only(self):
        first = self.experiment("algo:=td3", "n:=3", "steps:=20", "options:={start_steps: 1000}",
                                "out:=" + self.tmp + "/first")
        self.assertEqual(first.returncode, 0, first.stdout[-3000:])
        second = self.experiment("algo:=td3", "steps:=20", "out:=" + self.tmp + "/second")
        self.assertEqual(second.returncode, 0, second.stdout[-3000:])
        with open(self.tmp + "/first/config.yaml") as f:
            first_config = yaml.safe_load(f)
        with open(self.tmp + "/second/config.yaml") as f:
            second_config = yaml.safe_load(f)
        self.assertEqual((first_config["n"], first_config["start_steps"]), (3, 1000))
        self.assertEqual((second_config["n"], second_config["start_steps"]), (1, 10000))

    def test_a_stray_publisher_on_agent_action_stops_the_run_naming_it(self):
        with bounded.Background(["rosrun", "pomdp_rl", "experiment", "bag:=false", "steps:=200000",
                                 "out:=" + self.tmp + "/intruded"]) as run:
            stray = rospy.Publisher("/agent/action", Action, queue_size=10)
            deadline = time.monotonic() + 60
            while time.monotonic() < deadline and stray.get_num_connections() == 0:
                time.sleep(0.05)
            self.assertGreater(stray.get_num_connections(), 0, "the simulator never subscribed")
            episodes = self.tmp + "/intruded/episodes.csv"  # training: the agent's actions come first
            while time.monotonic() < deadline and not (os.path.exists(episodes) and len(open(episodes).readlines()) > 2):
                time.sleep(0.05)
            while run.poll() is None and time.monotonic() < deadline + 60:
                stray.publish(Action(evaluation=False, episode=0, step=0, torques=[0.0, 0.0, 0.0]))
                time.sleep(0.01)
            returncode, output = run.finish(timeout=60)
        self.assertEqual(returncode, 1, output[-3000:])
        self.assertIn("a second publisher, %s, besides" % rospy.get_name(), output)
        self.assertFalse(os.path.exists(self.tmp + "/intruded/COMPLETE"))

    def test_an_outside_reset_is_refused_and_changes_nothing(self):
        # Someone else's sim/reset during a lockstep run: refused (only the run's agent resets
        # the simulator), and so is a dynamic_reconfigure of its stage (a training run's variant
        # is its config's); the run's files are an undisturbed run's.
        run = dict(RUN, steps="2000")
        local = self.tmp + "/reset_local"
        train = ["rosrun", "pomdp_rl", "train", "--out", local, "--quiet"]
        train += ["--%s=%s" % kv for kv in run.items()] + ["--set=%s=%s" % kv for kv in OPTIONS.items()]
        self.assertEqual(bounded.run(train, timeout=300).returncode, 0)
        out = self.tmp + "/reset_intruded"
        options = "{" + ", ".join("%s: %s" % kv for kv in OPTIONS.items()) + "}"
        launch = ["rosrun", "pomdp_rl", "experiment", "bag:=false", "out:=" + out, "options:=" + options]
        launch += ["%s:=%s" % kv for kv in run.items()]
        refused = reconfigure_refused = 0
        # Its output goes to a file: the refusals it logs would fill a pipe no one reads until the
        # run's end, and the run would stop there.
        with bounded.Background(launch) as process:
            rospy.wait_for_service("/sim/reset", 60)
            reset = rospy.ServiceProxy("/sim/reset", Reset)
            rospy.wait_for_service("/degradation/stage_0_rn/set_parameters", 60)
            reconfigure = rospy.ServiceProxy("/degradation/stage_0_rn/set_parameters", Reconfigure)
            louder = Config(doubles=[DoubleParameter(name="sigma", value=0.5)])
            deadline = time.monotonic() + 300
            while process.poll() is None and time.monotonic() < deadline:
                try:
                    reset(True)
                except rospy.ServiceException:
                    refused += 1
                except rospy.ROSException:
                    break  # the simulator has gone with the run's end
                try:
                    reconfigure(louder)
                except rospy.ServiceException:
                    reconfigure_refused += 1
                except rospy.ROSException:
                    break
                time.sleep(0.05)
            returncode, output = process.finish(timeout=120)
        self.assertEqual(returncode, 0, output[-3000:])
        self.assertGreater(refused, 0)
        self.assertGreater(reconfigure_refused, 0)
        self.assertIn("sim: sim/reset refused from %s: only /pomdp_rl_manager (the run's agent)" % rospy.get_name(),
                      output)
        self.assertIn("/degradation/stage_0_rn: set_parameters refused from %s" % rospy.get_name(), output)
        for name in ("progress.csv", "episodes.csv"):
            self.assertEqual(read_csv(out + "/" + name), read_csv(local + "/" + name), name)

    def test_an_intruder_publishing_before_the_run_is_named(self):
        # The launch names each lockstep topic's publisher, so a node already publishing on
        # agent/observation (or agent/action) when the run starts is the intruder, not the run;
        # in separate processes agent/observation's is the chain's last stage.
        for topic, message, layout, publisher in (
                ("/agent/observation", Observation(entry_names=["x"], observation=[0.0]), "false", "/pomdp_rl_manager"),
                ("/agent/action", Action(torques=[0.0, 0.0, 0.0]), "false", "/pomdp_rl_manager"),
                ("/agent/observation", Observation(entry_names=["x"], observation=[0.0]), "true",
                 "/degradation/stage_0_rn")):
            stray = rospy.Publisher(topic, type(message), queue_size=10)
            stop = threading.Event()

            def publish():
                while not stop.is_set():
                    stray.publish(message)
                    time.sleep(0.01)

            thread = threading.Thread(target=publish)
            thread.start()
            try:
                r = self.experiment("steps:=200000", "variant:=rn", "separate_processes:=" + layout,
                                    "out:=" + self.tmp + "/early" + topic.replace("/", "_") + layout, timeout=120)
            finally:
                stop.set()
                thread.join()
                stray.unregister()
            output = r.stdout + r.stderr
            self.assertEqual(r.returncode, 1, output[-3000:])
            self.assertIn("%s: a second publisher, %s, besides %s" % (topic, rospy.get_name(), publisher), output)

    def test_a_stage_process_dies_with_its_degradation_chain(self):
        chain = subprocess.Popen(["rosrun", "pomdp_rl", "degradation_chain", "_variant:=rn", "_manager:=",
                                  "__name:=orphan_test_chain", "__ns:=/orphan_test"],
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        stage = "__name:=stage_0_rn __ns:=/orphan_test"  # this chain's stage, not another test's
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline and not self.processes(stage):
            time.sleep(0.1)
        self.assertTrue(self.processes(stage), "the stage process never started")
        chain.kill()  # SIGKILL: the chain cannot stop its stages itself
        chain.wait()
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and self.processes(stage):
            time.sleep(0.1)
        self.assertEqual(self.processes(stage), [], "a stage process outlived its degradation_chain")

    @staticmethod
    def processes(pattern):
        r = subprocess.run(["pgrep", "-f", "--", pattern], capture_output=True, text=True)
        return r.stdout.split()


if __name__ == "__main__":
    # graph.test runs GraphTest, graph_hardening.test (argument "hardening") GraphHardeningTest:
    # two rostests, each with its own roscore and time limit, that ctest -j runs side by side.
    hardening = "hardening" in sys.argv[1:]
    rospy.init_node("graph_hardening_test" if hardening else "graph_test")
    rostest.rosrun("pomdp_rl", "graph_hardening" if hardening else "graph",
                   GraphHardeningTest if hardening else GraphTest)
