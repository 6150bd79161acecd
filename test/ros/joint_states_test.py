#!/usr/bin/env python3
"""The degradation nodelets on sensor_msgs/JointState: over 10000 constructed joint states, noise
has its sigma (within 5%) on position, velocity and effort, flicker blanks whole messages at its
rate (within 1%), dropout zeroes entries at its rate (within 1%), delay delivers k messages late,
RV empties velocity and keeps the rest; a stage told to act on one array leaves the others; every
stage keeps the header, the names and their order; a joint state whose arrays disagree with its
names is dropped."""
import math
import threading
import unittest

import registered
import rospy
import rostest
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import JointState

NAMES = ["hip", "knee", "ankle"]
COUNT = 10000


class Graph:
    def __init__(self):
        self.pub = rospy.Publisher("/js/in", JointState, queue_size=COUNT)
        # The stages' outputs that the launch file gives, e.g. /js/rv.
        self.stages = registered.outputs_of_launched_stages("/js/")
        self.received = {s: [] for s in self.stages}
        self.errors = []
        self.cond = threading.Condition()
        self.subs = [rospy.Subscriber("/js/" + s, JointState, self.on_message, s, queue_size=COUNT) for s in self.stages]
        rospy.Subscriber("/rosout", Log, self.on_log, queue_size=1000)
        deadline = rospy.Time.now() + rospy.Duration(30)
        while any(s.get_num_connections() == 0 for s in self.subs):
            if rospy.Time.now() > deadline:
                raise RuntimeError("the stage nodelets did not connect")
            rospy.sleep(0.05)

    def on_message(self, message, stage):
        with self.cond:
            self.received[stage].append(message)
            self.cond.notify_all()

    def on_log(self, log):
        if log.level >= Log.ERROR:
            with self.cond:
                self.errors.append(log.msg)
                self.cond.notify_all()

    def wait(self, count, timeout=60.0):
        deadline = rospy.get_time() + timeout
        with self.cond:
            while any(len(self.received[s]) < count for s in self.stages):
                left = deadline - rospy.get_time()
                if left <= 0:
                    raise AssertionError("outputs: %s of %d" % ({s: len(self.received[s]) for s in self.stages}, count))
                self.cond.wait(left)


def make(i):
    m = JointState()
    m.header.stamp = rospy.Time(0.008 * (i + 1))
    m.header.frame_id = "robot"
    m.name = NAMES
    m.position = [math.sin(0.01 * i + j) + j + 2.5 for j in range(3)]  # never 0
    m.velocity = [math.cos(0.02 * i + j) + j + 5.5 for j in range(3)]
    m.effort = [0.1 * j + 1.5 for j in range(3)]
    return m


def arrays(m):
    return list(m.position) + list(m.velocity) + list(m.effort)


def std(xs):
    mean = sum(xs) / len(xs)
    return math.sqrt(sum((x - mean) ** 2 for x in xs) / len(xs)), mean


class JointStatesTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("joint_states_test")
        cls.graph = Graph()
        cls.inputs = [make(i) for i in range(COUNT)]
        for i, m in enumerate(cls.inputs):
            cls.graph.pub.publish(m)
            if (i + 1) % 500 == 0:  # the stages queue 1000 messages: let them catch up, none dropped
                cls.graph.wait(i + 1)

    def outputs(self, stage):
        return self.graph.received[stage][:COUNT]

    def test_header_names_and_order_are_kept(self):
        for stage in self.graph.stages:
            outs = self.outputs(stage)
            self.assertEqual(len(outs), COUNT, stage)
            for m, o in zip(self.inputs, outs):
                self.assertEqual((o.header.stamp, o.header.frame_id), (m.header.stamp, "robot"), stage)
                self.assertEqual(list(o.name), NAMES, stage)

    def test_pass_through_is_unchanged(self):
        for m, o in zip(self.inputs, self.outputs("pass")):
            self.assertEqual(arrays(o), arrays(m))

    def test_velocity_strip_empties_velocity_and_keeps_the_rest(self):
        for m, o in zip(self.inputs, self.outputs("rv")):
            self.assertEqual(list(o.velocity), [])
            self.assertEqual((list(o.position), list(o.effort)), (list(m.position), list(m.effort)))

    def test_noise_has_mean_zero_and_sigma_on_every_array(self):
        for array in ("position", "velocity", "effort"):
            noise = [b - a for m, o in zip(self.inputs, self.outputs("rn"))
                     for a, b in zip(getattr(m, array), getattr(o, array))]
            self.assertEqual(len(noise), 3 * COUNT)
            s, mean = std(noise)
            self.assertAlmostEqual(s, 0.1, delta=0.1 * 0.05, msg=array)
            self.assertAlmostEqual(mean, 0.0, delta=4 * 0.1 / math.sqrt(len(noise)), msg=array)

    def test_a_stage_on_one_array_leaves_the_others(self):
        noise = []
        for m, o in zip(self.inputs, self.outputs("rn_velocity")):
            self.assertEqual((list(o.position), list(o.effort)), (list(m.position), list(m.effort)))
            noise += [b - a for a, b in zip(m.velocity, o.velocity)]
        s, _ = std(noise)
        self.assertAlmostEqual(s, 0.5, delta=0.5 * 0.05)

    def test_flicker_blanks_whole_messages_at_its_rate(self):
        blank = sum(all(x == 0 for x in arrays(o)) for o in self.outputs("flk"))
        unchanged = sum(arrays(o) == arrays(m) for m, o in zip(self.inputs, self.outputs("flk")))
        self.assertEqual(blank + unchanged, COUNT)
        self.assertAlmostEqual(blank / COUNT, 0.2, delta=0.01)

    def test_dropout_zeroes_entries_at_its_rate(self):
        zeros = sum(x == 0 for o in self.outputs("rsm") for x in arrays(o))
        kept = sum(a == b for m, o in zip(self.inputs, self.outputs("rsm")) for a, b in zip(arrays(m), arrays(o)))
        self.assertEqual(zeros + kept, 9 * COUNT)
        self.assertAlmostEqual(zeros / (9 * COUNT), 0.1, delta=0.01)

    def test_delay_delivers_k_messages_late(self):
        for i, o in enumerate(self.outputs("dly")):
            self.assertEqual(arrays(o), arrays(self.inputs[max(i - 2, 0)]))
            self.assertEqual(o.header.stamp, self.inputs[i].header.stamp)  # the header is the message's own

    def test_a_joint_state_whose_arrays_disagree_with_its_names_is_dropped(self):
        # After the episode setUpClass sent (the other tests read its first COUNT outputs only).
        graph = self.graph
        before = {s: len(graph.received[s]) for s in graph.stages}
        bad = make(COUNT)
        bad.velocity = bad.velocity[:2]
        graph.pub.publish(bad)
        graph.pub.publish(make(COUNT + 1))
        graph.wait(max(before.values()) + 1)
        for stage in self.graph.stages:
            if stage == "pass":
                continue  # the pass-through forwards what it gets
            self.assertEqual(graph.received[stage][before[stage]].header.stamp, make(COUNT + 1).header.stamp, stage)
        deadline = rospy.get_time() + 10
        with graph.cond:
            while not any("velocity has 2 values but name has 3 joints" in e for e in graph.errors):
                self.assertGreater(deadline - rospy.get_time(), 0, graph.errors)
                graph.cond.wait(deadline - rospy.get_time())


if __name__ == "__main__":
    rostest.rosrun("pomdp_rl", "joint_states", JointStatesTest)
