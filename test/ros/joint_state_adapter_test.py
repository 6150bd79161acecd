#!/usr/bin/env python3
"""The joint-state adapter stands in for the simulator: fed each simulator's own sim/joint_states
(and, for a floating root, sim/odometry), it gives the simulator's sim/observation, entry for
entry and with the same layout and stamp, to within float rounding, for every registered task
over training and evaluation episodes; and a joint state of the wrong joints gives no observation and an error
naming the missing and the unexpected joints."""
import math
import queue
import random
import re
import threading
import unittest

import registered
import rospy
import rostest
from pomdp_rl.msg import Action, Observation
from pomdp_rl.srv import Reset
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import JointState

# Humanoid's body blocks (cinert, cvel, actuator forces, cfrc_ext): v4's simulator gives them as
# mj_step leaves them, from its last substep's state before the integration, which no joint
# state carries; the adapter gives those of the state it is sent (docs/ros.md).
BODY_BLOCK = re.compile(r"\.(cinert[0-9]+|cvel\.|[a-z]*\.?actuator_force|cfrc_ext\.)")
STEPS = 60  # per task, over episodes of at most EPISODE steps, training and evaluation in turn
EPISODE = 20


def key(stamp):
    return stamp.secs, stamp.nsecs


class Task:
    """One task's simulator and adapter: steps the simulator with random actions and keeps both outputs."""

    def __init__(self, name, action_size):
        self.name, self.action_size = name, action_size
        self.sim, self.adapted = queue.Queue(), {}
        self.cond = threading.Condition()
        rospy.Subscriber("/%s/sim/observation" % name, Observation, self.sim.put, queue_size=1000)
        self.adapter_sub = rospy.Subscriber("/%s/adapter/observation" % name, Observation, self.on_adapted,
                                            queue_size=1000)
        self.actions = rospy.Publisher("/%s/agent/action" % name, Action, queue_size=100)
        rospy.wait_for_service("/%s/sim/reset" % name, 60)
        self.reset = rospy.ServiceProxy("/%s/sim/reset" % name, Reset)

    def on_adapted(self, message):
        with self.cond:
            self.adapted[key(message.header.stamp)] = message
            self.cond.notify_all()

    def connected(self):
        return self.actions.get_num_connections() > 0 and self.adapter_sub.get_num_connections() > 0

    def run(self, steps, rng):
        """Returns the simulator's observations of `steps` steps (resets included)."""
        seen = []
        evaluation = False
        while len(seen) < steps:
            self.reset(evaluation)
            while True:
                o = self.sim.get(timeout=30)
                seen.append(o)
                if o.terminated or o.truncated or o.step >= EPISODE or len(seen) >= steps:
                    break
                a = Action()
                a.episode, a.step, a.evaluation = o.episode, o.step, o.evaluation
                a.torques = [rng.uniform(-1, 1) for _ in range(self.action_size)]
                self.actions.publish(a)
            evaluation = not evaluation
        return seen

    def adapted_at(self, stamp, timeout=30):
        deadline = rospy.get_time() + timeout
        with self.cond:
            while key(stamp) not in self.adapted:
                left = deadline - rospy.get_time()
                if left <= 0:
                    return None
                self.cond.wait(left)
            return self.adapted[key(stamp)]


class JointStateAdapterTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("joint_state_adapter_test")
        cls.errors = []
        cls.errors_cond = threading.Condition()
        rospy.Subscriber("/rosout", Log, cls.on_log, queue_size=1000)
        cls.nodes = registered.Nodes()
        for name in registered.tasks():
            cls.nodes.nodelet("pomdp_rl/Sim", "sim", "/" + name, "/adapter_manager",
                              {"task": name, "seed": 4, "action_timeout": 0})
            cls.nodes.nodelet("pomdp_rl/JointStateAdapter", "adapter", "/" + name, "/adapter_manager",
                              {"task": name, "joint_states_topic": "sim/joint_states",
                               "odometry_topic": "sim/odometry", "output_topic": "adapter/observation"})
        cls.tasks = {name: Task(name, size) for name, size in registered.tasks().items()}
        deadline = rospy.get_time() + 60
        while not all(t.connected() for t in cls.tasks.values()):
            if rospy.get_time() > deadline:
                raise RuntimeError("the simulators and adapters did not connect")
            rospy.sleep(0.05)
        rospy.sleep(0.5)  # the adapters' own subscriptions to the simulators connect too

    @classmethod
    def tearDownClass(cls):
        cls.nodes.stop()

    @classmethod
    def on_log(cls, log):
        if log.level >= Log.ERROR:
            with cls.errors_cond:
                cls.errors.append(log.msg)
                cls.errors_cond.notify_all()

    def test_the_adapter_reproduces_the_simulators_observations(self):
        rng = random.Random(5)
        for name, task in self.tasks.items():
            observations = task.run(STEPS, rng)
            self.assertEqual(len(observations), STEPS)
            self.assertTrue(any(o.evaluation for o in observations) and not all(o.evaluation for o in observations))
            largest, largest_block = 0.0, 0.0
            for o in observations:
                a = task.adapted_at(o.header.stamp)
                self.assertIsNotNone(a, "%s: no adapted observation for stamp %s" % (name, o.header.stamp))
                self.assertEqual(list(a.entry_names), list(o.entry_names), name)
                self.assertEqual(list(a.entry_kinds), list(o.entry_kinds), name)
                self.assertEqual(len(a.observation), len(o.observation), name)
                for entry, x, y in zip(o.entry_names, a.observation, o.observation):
                    self.assertTrue(math.isfinite(x), (name, entry))
                    if BODY_BLOCK.search(entry):
                        largest_block = max(largest_block, abs(x - y))
                    else:
                        largest = max(largest, abs(x - y))
            # Exact, but for a floating root's linear velocity, which odometry carries in the body frame.
            self.assertLessEqual(largest, 1e-12, name)
            print("%s: joint entries within %.3g, body blocks within %.3g" % (name, largest, largest_block))

    def test_joint_states_of_other_joints_are_refused_by_name(self):
        pub = rospy.Publisher("/bad/joint_states", JointState, queue_size=10)
        out = queue.Queue()
        rospy.Subscriber("/bad/observation", Observation, out.put, queue_size=10)
        while pub.get_num_connections() == 0:
            rospy.sleep(0.05)
        m = JointState()
        m.name = ["rootx", "rootz", "rooty", "thigh_joint", "leg_joint", "gripper"]
        m.position, m.velocity = [0.0] * 6, [0.0] * 6
        deadline = rospy.get_time() + 20
        with self.errors_cond:
            while not any("missing foot_joint; unexpected gripper" in e for e in self.errors):
                self.assertGreater(deadline - rospy.get_time(), 0, self.errors)
                pub.publish(m)
                self.errors_cond.wait(0.5)
        with self.assertRaises(queue.Empty):
            out.get(timeout=0.5)


if __name__ == "__main__":
    rostest.rosrun("pomdp_rl", "joint_state_adapter", JointStateAdapterTest)
