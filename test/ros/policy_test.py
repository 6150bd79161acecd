#!/usr/bin/env python3
"""The deployable policy on a real roscore. A short TD3 run is trained and exported with the
tools; policy_node runs the policy file (Eigen, no libtorch) answering sim_node's evaluation
episodes in lockstep, and gives the returns and lengths that `play` gives for the run (and so does
a run trained with an observer, whose policy file carries it; a policy file without one is
refused where an observer is expected); a second
policy_node, fed by the test, answers an observation of the right layout with the policy's
action on both of its outputs, sends zero torque for an observation of another layout naming the
difference, zero torque without an error before its first input, and zero torque with an error
once no input has come for its timeout."""
import json
import queue
import re
import shutil
import subprocess
import tempfile
import threading
import time
import unittest

import bounded
import rosgraph
import rospy
import rostest
from pomdp_rl.msg import Action, Observation
from pomdp_rl.srv import Describe, Reset
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

EPISODES = 3
TRAIN = ["--task", "hopper", "--algo", "td3", "--seed", "3", "--steps", "1000", "--quiet"]
OBSERVER = "ema:alpha=0.5+stack:k=2"
OPTIONS = {"start_steps": 300, "update_after": 300, "update_every": 50, "eval_every": 1000, "eval_episodes": 1}


def tool(name, *args):
    return bounded.run(["rosrun", "pomdp_rl", name] + list(args), timeout=300)


def start_node(name, **params):
    args = ["rosrun", "pomdp_rl", "policy_node", "__name:=" + name] + ["_%s:=%s" % kv for kv in params.items()]
    return subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


class PolicyTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("policy_test")
        cls.errors = []
        cls.cond = threading.Condition()
        rospy.Subscriber("/rosout", Log, cls.on_log, queue_size=1000)
        cls.tmp = tempfile.mkdtemp(prefix="pomdp_rl_policy_")
        cls.run_dir, cls.file = cls.tmp + "/run", cls.tmp + "/hopper.policy"
        options = ["--set=%s=%s" % kv for kv in OPTIONS.items()]
        trained = tool("train", "--out", cls.run_dir, *(TRAIN + options))
        assert trained.returncode == 0, trained.stdout + trained.stderr
        exported = tool("export", cls.run_dir, "--out", cls.file)
        assert exported.returncode == 0, exported.stdout + exported.stderr
        cls.observed_run, cls.observed_file = cls.tmp + "/observed_run", cls.tmp + "/observed.policy"
        trained = tool("train", "--out", cls.observed_run, "--observer", OBSERVER, *(TRAIN + options))
        assert trained.returncode == 0, trained.stdout + trained.stderr
        exported = tool("export", cls.observed_run, "--out", cls.observed_file)
        assert exported.returncode == 0, exported.stdout + exported.stderr
        cls.nodes = [
            start_node("lockstep_policy", policy=cls.file, input_topic="/sim/observation",
                       action_topic="/agent/action", command_topic="/lockstep/command", timeout=0),
            start_node("observed_policy", policy=cls.observed_file, observer=OBSERVER,
                       input_topic="/observed/sim/observation", action_topic="/observed/agent/action",
                       command_topic="/observed/command", timeout=0),
            start_node("watched_policy", policy=cls.file, input_topic="/watched/observation",
                       action_topic="/watched/action", command_topic="/watched/command", timeout=0.3),
            start_node("joint_policy", policy=cls.file, input="joint_states", joint_states_topic="/joint/joint_states",
                       action_topic="/joint/action", command_topic="/joint/command", timeout=0),
        ]

    @classmethod
    def tearDownClass(cls):
        for node in cls.nodes:
            node.terminate()
            node.wait(timeout=20)
        shutil.rmtree(cls.tmp, ignore_errors=True)

    @classmethod
    def on_log(cls, log):
        if log.level >= Log.ERROR:
            with cls.cond:
                cls.errors.append(log.msg)
                cls.cond.notify_all()

    def wait_for_error(self, text, timeout=20):
        deadline = rospy.get_time() + timeout
        with self.cond:
            while not any(text in e for e in self.errors):
                self.assertGreater(deadline - rospy.get_time(), 0, "no error with %r in %s" % (text, self.errors))
                self.cond.wait(deadline - rospy.get_time())

    def test_the_export_tool_refuses_bad_input(self):
        self.assertEqual(tool("export", "--help").returncode, 0)
        missing = tool("export", self.tmp + "/no_such_run")
        self.assertEqual(missing.returncode, 2, missing.stderr)
        self.assertIn("no_such_run", missing.stderr)

    def test_in_lockstep_it_plays_the_returns_of_play(self):
        self.check_plays_the_returns_of_play(self.run_dir, "", "/lockstep_policy")

    def test_with_an_observer_it_plays_the_returns_of_play(self):
        self.check_plays_the_returns_of_play(self.observed_run, "/observed", "/observed_policy")

    def test_a_policy_file_without_the_expected_observer_is_refused(self):
        r = bounded.run(["rosrun", "pomdp_rl", "policy_node", "__name:=expects_observer", "_policy:=" + self.file,
                         "_observer:=" + OBSERVER], timeout=60)
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertIn("observer: %s expected; the policy file %s carries none" % (OBSERVER, self.file),
                      r.stdout + r.stderr)

    def check_plays_the_returns_of_play(self, run_dir, ns, policy_node):
        """The policy node answering the simulator of namespace `ns` in lockstep gives play's episodes."""
        played = tool("play", run_dir, "--episodes", str(EPISODES))
        self.assertEqual(played.returncode, 0, played.stderr)
        expected = [(float(r), int(n)) for r, n in re.findall(r"return (\S+), (\d+) steps", played.stdout)]
        self.assertEqual(len(expected), EPISODES, played.stdout)

        observations = queue.Queue()
        rospy.Subscriber(ns + "/sim/observation", Observation, observations.put, queue_size=1000)
        rospy.wait_for_service(ns + "/sim/describe", 30)
        self.assertEqual(rospy.ServiceProxy(ns + "/sim/describe", Describe)().seed, 3)
        wait_subscribed(ns + "/sim/observation", policy_node)
        wait_subscribed(ns + "/agent/action", ns + "/sim")
        wait_subscribed(ns + "/sim/observation", rospy.get_name())
        rospy.sleep(0.5)  # the connections themselves follow the registrations
        reset = rospy.ServiceProxy(ns + "/sim/reset", Reset)
        got = []
        for _ in range(EPISODES):
            reset(True)
            total, steps = 0.0, 0
            while True:
                o = observations.get(timeout=30)
                if o.step > 0:
                    total += o.original_reward
                    steps = o.step
                if o.terminated or o.truncated:
                    break
            got.append((total, steps))
        for (r_play, n_play), (r_graph, n_graph) in zip(expected, got):
            self.assertEqual(n_graph, n_play, (expected, got))
            # float32 (libtorch) against double (Eigen) arithmetic: actions agree to ~1e-7
            self.assertAlmostEqual(r_graph, r_play, delta=1e-3 * max(1.0, abs(r_play)), msg=(expected, got))

    def test_joint_state_input_gives_the_action_of_the_same_observation(self):
        # Hopper's joints in another order, rootx (not observed) anywhere; velocities unclipped (< 10).
        commands = queue.Queue()
        rospy.Subscriber("/joint/command", Float64MultiArray, commands.put, queue_size=100)
        pub = rospy.Publisher("/joint/joint_states", JointState, queue_size=10)
        wait_subscribed("/joint/joint_states", "/joint_policy")
        while pub.get_num_connections() == 0:
            rospy.sleep(0.1)
        js = JointState()
        js.name = ["foot_joint", "rootx", "rootz", "rooty", "thigh_joint", "leg_joint"]
        js.position = [GOOD[4], 0.7, GOOD[0], GOOD[1], GOOD[2], GOOD[3]]
        js.velocity = [GOOD[10], GOOD[5], GOOD[6], GOOD[7], GOOD[8], GOOD[9]]
        pub.publish(js)
        command = list(commands.get(timeout=10).data)
        # The same observation through the Observation input (the watched node).
        answers = queue.Queue()
        rospy.Subscriber("/watched/action", Action, answers.put, queue_size=1000)
        obs_pub = rospy.Publisher("/watched/observation", Observation, queue_size=10)
        while obs_pub.get_num_connections() == 0:
            rospy.sleep(0.1)
        describe = rospy.ServiceProxy("/sim/describe", Describe)()
        o = Observation()
        o.episode, o.step = 9, 1
        o.entry_names, o.entry_kinds, o.observation = describe.entry_names, describe.entry_kinds, GOOD
        obs_pub.publish(o)
        while True:
            a = answers.get(timeout=10)
            if (a.episode, a.step) == (9, 1):
                break
        self.assertEqual(command, list(a.torques))
        self.assertTrue(any(t != 0 for t in command))
        js.name[0] = "toe_joint"
        pub.publish(js)
        self.assertEqual(list(commands.get(timeout=10).data), [0.0] * 3)
        self.wait_for_error("missing foot_joint; unexpected toe_joint")

    def test_a_policy_for_another_number_of_actuators_is_refused(self):
        r = bounded.run(["rosrun", "pomdp_rl", "policy_node", "__name:=six_motors", "_policy:=" + self.file,
                         "_actuators:=6"], timeout=60)
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertIn("actuators: the robot has 6; this policy (hopper) drives 3", r.stdout + r.stderr)

    def test_before_its_first_input_a_policy_sends_zero_torque_without_an_error(self):
        actions = queue.Queue()
        rospy.Subscriber("/fresh/action", Action, actions.put, queue_size=1000)
        node = start_node("fresh_policy", policy=self.file, input_topic="/fresh/observation",
                          action_topic="/fresh/action", command_topic="/fresh/command", timeout=0.3)
        try:
            self.assertEqual(list(actions.get(timeout=30).torques), [0.0] * 3)
            rospy.sleep(1.0)  # three timeouts without an input
            self.assertEqual(list(actions.get(timeout=10).torques), [0.0] * 3)
            with self.cond:
                self.assertFalse([e for e in self.errors if "fresh_policy" in e], self.errors)
        finally:
            node.terminate()
            node.wait(timeout=20)

    def test_watched_policy_answers_refuses_and_times_out(self):
        commands = queue.Queue()
        actions = queue.Queue()
        rospy.Subscriber("/watched/command", Float64MultiArray, commands.put, queue_size=1000)
        rospy.Subscriber("/watched/action", Action, actions.put, queue_size=1000)
        pub = rospy.Publisher("/watched/observation", Observation, queue_size=10)
        wait_subscribed("/watched/observation", "/watched_policy")
        deadline = rospy.get_time() + 30
        while pub.get_num_connections() == 0:
            self.assertGreater(deadline - rospy.get_time(), 0, "the watched policy_node did not connect")
            rospy.sleep(0.1)
        describe = rospy.ServiceProxy("/sim/describe", Describe)()
        good = Observation()
        good.episode, good.step = 4, 7
        good.entry_names, good.entry_kinds = describe.entry_names, describe.entry_kinds
        good.observation = GOOD
        # Its input (the joint-state test's) has stopped: zero torque, with an error.
        self.wait_for_error("watched_policy: zero torque: no input for more than 0.3 s")
        self.assertEqual(list(actions.get(timeout=10).torques), [0.0] * 3)

        def next_answer(step):
            deadline = rospy.get_time() + 10
            while True:
                a = actions.get(timeout=10)
                if a.step == step and a.episode == 4:
                    return a
                self.assertGreater(deadline - rospy.get_time(), 0)

        pub.publish(good)
        answer = next_answer(7)
        self.assertEqual(len(answer.torques), 3)
        self.assertTrue(any(t != 0 for t in answer.torques), answer.torques)
        self.assertTrue(all(-1 <= t <= 1 for t in answer.torques))

        bad = Observation()
        bad.episode, bad.step = 4, 8
        bad.entry_names = list(describe.entry_names)[:5]  # velocities stripped: another layout
        bad.entry_kinds = list(describe.entry_kinds)[:5]
        bad.observation = good.observation[:5]
        pub.publish(bad)
        self.assertEqual(list(next_answer(8).torques), [0.0] * 3)
        self.wait_for_error("5 entries where 11 were expected")

        # Another robot's observation (Walker2d's, 6 motors): zero torque for that robot.
        described = json.loads(tool("train", "--describe").stdout)
        walker = next(t for t in described["tasks"] if t["name"] == "walker2d")
        other = Observation()
        other.episode, other.step = 4, 9
        other.entry_names = [e["name"] for e in walker["observation"]]
        other.entry_kinds = [{"position": 0, "velocity": 1, "other": 2}[e["kind"]] for e in walker["observation"]]
        other.observation = [0.0] * len(other.entry_names)
        rospy.sleep(1.1)  # the node logs a zero torque's error at most once a second
        pub.publish(other)
        self.assertEqual(list(next_answer(9).torques), [0.0] * 6)
        self.wait_for_error("zero torque (6 actuators, the input is walker2d's observation)")

        # The input stops: zero torque on both outputs, with an error.
        rospy.sleep(0.5)
        while not commands.empty():
            commands.get()
        command = commands.get(timeout=5)
        self.assertEqual(list(command.data), [0.0] * 3)
        self.wait_for_error("no input for more than 0.3 s")


GOOD = [1.25, 0.01, -0.02, 0.03, 0.1, 0.5, -0.2, 0.1, 0.3, -0.4, 0.2]  # a Hopper observation


def wait_subscribed(topic, node, timeout=60):
    """Waits until the master lists `node` among the subscribers of `topic`."""
    master = rosgraph.Master(rospy.get_name())
    deadline = time.time() + timeout
    while True:
        _, subscribers, _ = master.getSystemState()
        if node in dict(subscribers).get(topic, []):
            return
        if time.time() > deadline:
            raise AssertionError("%s did not subscribe to %s" % (node, topic))
        time.sleep(0.1)


if __name__ == "__main__":
    rostest.rosrun("pomdp_rl", "policy", PolicyTest)
