#!/usr/bin/env python3
"""The degradation nodelets on a real roscore: each output has its transform's layout and
statistics, every other field passes through, a dynamic_reconfigure change of sigma applies from
the next message on, and a run-time value the core refuses (negative, NaN) is refused, not clamped."""
import math
import threading
import unittest

import dynamic_reconfigure.client
import registered
import rospy
import rostest
from pomdp_rl.msg import Observation

POSITION, VELOCITY, OTHER = Observation.POSITION, Observation.VELOCITY, Observation.OTHER


def make_layout(size):
    """Alternating positions and velocities, with an 'other' entry every fifth place."""
    kinds = [OTHER if i % 5 == 4 else (POSITION if i % 2 == 0 else VELOCITY) for i in range(size)]
    names = ["e%d.%s" % (i, {POSITION: "pos", VELOCITY: "vel", OTHER: "other"}[k]) for i, k in enumerate(kinds)]
    return names, kinds


class Graph:
    """Publishes constructed observations to /test/in and collects every stage's output."""

    def __init__(self):
        self.pub = rospy.Publisher("/test/in", Observation, queue_size=10000)
        # The stages' outputs that the launch file gives, e.g. /test/rv.
        self.stages = registered.outputs_of_launched_stages("/test/")
        self.received = {s: [] for s in self.stages}
        self.cond = threading.Condition()
        self.subs = [rospy.Subscriber("/test/" + s, Observation, self.on_message, s, queue_size=10000) for s in self.stages]
        deadline = rospy.Time.now() + rospy.Duration(30)
        # Each stage offers its output once its input is connected, so this covers both ends.
        while any(s.get_num_connections() == 0 for s in self.subs):
            if rospy.Time.now() > deadline:
                raise RuntimeError("the stage nodelets did not connect")
            rospy.sleep(0.05)
        self.step = 0
        self.episode = 0

    def on_message(self, message, stage):
        with self.cond:
            self.received[stage].append(message)
            self.cond.notify_all()

    def send(self, values, names, kinds, step, evaluation=False):
        m = Observation()
        m.header.stamp = rospy.Time(0.008 * step)
        m.episode, m.step, m.evaluation = self.episode, step, evaluation
        m.observation = values
        m.entry_names, m.entry_kinds = names, bytes(kinds)
        m.reward, m.original_reward = 0.5 * step, 0.25 * step
        m.terminated, m.truncated, m.unstable = False, step == 999, False
        self.pub.publish(m)

    def wait(self, count, stages=None, timeout=30.0):
        stages = stages or self.stages
        """Waits until each of `stages` has delivered `count` messages in all."""
        deadline = rospy.get_time() + timeout
        with self.cond:
            while any(len(self.received[s]) < count for s in stages):
                left = deadline - rospy.get_time()
                if left <= 0:
                    raise AssertionError("outputs: %s of %d" % ({s: len(self.received[s]) for s in stages}, count))
                self.cond.wait(left)


def std(xs):
    mean = sum(xs) / len(xs)
    return math.sqrt(sum((x - mean) ** 2 for x in xs) / len(xs)), mean


class NodeletsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("nodelets_test")
        cls.graph = Graph()
        cls.names, cls.kinds = make_layout(11)
        cls.inputs = []
        for step in range(3000):  # one episode of constructed observations, sent in order
            values = [math.sin(0.01 * step + i) + i + 2.5 for i in range(11)]  # never 0
            cls.inputs.append(values)
            cls.graph.send(values, cls.names, cls.kinds, step)
            if (step + 1) % 500 == 0:  # the stages queue 1000 messages: let them catch up, none dropped
                cls.graph.wait(step + 1)

    def outputs(self, stage):
        return self.graph.received[stage][:3000]

    def test_every_field_but_the_vector_and_layout_passes_through_in_order(self):
        for stage in self.graph.stages:
            for step, m in enumerate(self.outputs(stage)):
                self.assertEqual((m.episode, m.step, m.evaluation), (0, step, False), stage)
                self.assertEqual((m.reward, m.original_reward, m.truncated), (0.5 * step, 0.25 * step, step == 999))
                self.assertEqual(m.header.stamp, rospy.Time(0.008 * step))

    def test_pass_through_is_unchanged(self):
        for values, m in zip(self.inputs, self.outputs("pass")):
            self.assertEqual(list(m.observation), values)
            self.assertEqual(list(m.entry_names), self.names)

    def test_velocity_strip_keeps_exactly_the_position_and_other_entries(self):
        kept = [i for i, k in enumerate(self.kinds) if k != VELOCITY]
        for values, m in zip(self.inputs, self.outputs("rv")):
            self.assertEqual(list(m.entry_names), [self.names[i] for i in kept])
            self.assertNotIn(VELOCITY, list(m.entry_kinds))
            self.assertEqual(list(m.observation), [values[i] for i in kept])

    def test_noise_has_mean_zero_and_sigma(self):
        noise = [o - i for values, m in zip(self.inputs, self.outputs("rn")) for i, o in zip(values, m.observation)]
        s, mean = std(noise)  # 33000 draws: the standard error of s is about 0.4%
        self.assertAlmostEqual(s, 0.1, delta=0.1 * 0.02)
        self.assertAlmostEqual(mean, 0.0, delta=4 * 0.1 / math.sqrt(len(noise)))

    def test_flicker_blanks_whole_vectors_with_probability_p(self):
        blank = sum(all(x == 0 for x in m.observation) for m in self.outputs("flk"))
        unchanged = sum(list(m.observation) == v for v, m in zip(self.inputs, self.outputs("flk")))
        self.assertEqual(blank + unchanged, 3000)
        sd = math.sqrt(3000 * 0.3 * 0.7)
        self.assertLess(abs(blank - 900), 4 * sd)

    def test_dropout_zeroes_entries_with_probability_p(self):
        zeros = sum(o == 0 for m in self.outputs("rsm") for o in m.observation)
        kept = sum(o == i for v, m in zip(self.inputs, self.outputs("rsm")) for i, o in zip(v, m.observation))
        self.assertEqual(zeros + kept, 33000)
        self.assertLess(abs(zeros - 6600), 4 * math.sqrt(33000 * 0.2 * 0.8))

    def test_delay_delivers_k_steps_late(self):
        for step, m in enumerate(self.outputs("dly")):
            self.assertEqual(list(m.observation), self.inputs[max(step - 2, 0)])

    def test_sigma_change_takes_effect_from_the_next_message(self):
        graph = self.graph
        # The evaluation role: its own stage instance, so it may take another layout. One message
        # holds 2000 draws: its standard deviation tells sigma.
        names, kinds = make_layout(2000)
        values = [0.0] * 2000
        client = dynamic_reconfigure.client.Client("/noise", timeout=10)
        client.update_configuration({"sigma": 0.1})  # the launch file's value, whatever ran before
        before = len(graph.received["rn"])
        graph.send(values, names, kinds, 0, evaluation=True)
        graph.wait(before + 1, ["rn"])
        client.update_configuration({"sigma": 2.0})  # returns once the nodelet applied it
        graph.send(values, names, kinds, 1, evaluation=True)
        graph.wait(before + 2, ["rn"])
        s_before, _ = std(graph.received["rn"][before].observation)
        s_after, _ = std(graph.received["rn"][before + 1].observation)
        self.assertAlmostEqual(s_before, 0.1, delta=0.1 * 0.1)
        self.assertAlmostEqual(s_after, 2.0, delta=2.0 * 0.1)
        self.assertEqual(rospy.get_param("/noise/sigma"), 2.0)

    def test_run_time_values_are_the_cores_refused_not_clamped(self):
        # Sigma 20, which the core accepts, runs at 20; -1 and NaN, which the core refuses, are
        # refused and leave sigma at 20.
        graph = self.graph
        names, kinds = make_layout(2000)
        values = [0.0] * 2000
        client = dynamic_reconfigure.client.Client("/noise", timeout=10)
        self.assertEqual(client.update_configuration({"sigma": 20.0})["sigma"], 20.0)
        for refused in (-1.0, float("nan"), -30.0):
            self.assertEqual(client.update_configuration({"sigma": refused})["sigma"], 20.0, refused)
        self.assertEqual(rospy.get_param("/noise/sigma"), 20.0)
        before = len(graph.received["rn"])
        graph.send(values, names, kinds, 2, evaluation=True)
        graph.wait(before + 1, ["rn"])
        s, _ = std(graph.received["rn"][before].observation)
        self.assertAlmostEqual(s, 20.0, delta=20.0 * 0.1)
        flicker = dynamic_reconfigure.client.Client("/flicker", timeout=10)
        self.assertEqual(flicker.update_configuration({"p": 1.5})["p"], 0.3)
        self.assertEqual(flicker.update_configuration({"p": 1.0})["p"], 1.0)


if __name__ == "__main__":
    rostest.rosrun("pomdp_rl", "nodelets", NodeletsTest)
