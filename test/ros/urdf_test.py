#!/usr/bin/env python3
"""The simulator's tf tree is the URDF's, as robot_state_publisher computes it: for every
registered task and each robot of one's own (robots/, a task file each: one in MJCF, one given as
URDF), every transform robot_state_publisher publishes from the generated URDF and
sim/joint_states equals the simulator's own for the same stamp (to 1e-6), the fixed ones on
/tf_static included; a floating root (world -> its root body, which a URDF leaves to the
odometry: Ant's and Humanoid's) equals sim/odometry's pose; sim/joint_states carries the applied torques as effort (a held command)."""
import math
import subprocess
import threading
import unittest

import registered
import rospy
import rostest
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from tf2_msgs.msg import TFMessage

STEPS = 200  # stamps compared per task
TOLERANCE = 1e-6


def values(t):
    tr, r = t.transform.translation, t.transform.rotation
    sign = 1.0 if r.w >= 0 else -1.0  # q and -q are one rotation
    return [tr.x, tr.y, tr.z, sign * r.w, sign * r.x, sign * r.y, sign * r.z]


class Recorder:
    """The transforms of a tf topic by (stamp, parent, child), and other messages by stamp."""

    def __init__(self):
        self.lock = threading.Lock()
        self.recording = True
        self.transforms, self.static, self.odometry = {}, {}, {}

    def on_tf(self, store):
        def callback(message):
            with self.lock:
                if self.recording:
                    for t in message.transforms:
                        store[(t.header.stamp.to_nsec(), t.header.frame_id, t.child_frame_id)] = values(t)
        return callback

    def on_odometry(self, message):
        with self.lock:
            if self.recording:
                self.odometry[message.header.stamp.to_nsec()] = message

    def stamps(self):
        with self.lock:
            return len({k[0] for k in self.transforms})

    def stop(self):
        """No message changes what was recorded from here on: the tests iterate over it while
        the subscribers' threads still run."""
        with self.lock:
            self.recording = False


class UrdfTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("urdf_test")
        # every registered task, and the robots of one's own given by their task files (MJCF, URDF)
        sources = {task: task for task in registered.tasks()}
        sources.update(registered.robot_task_files())
        cls.tasks = list(sources)
        cls.nodes = registered.Nodes()
        for task, source in sources.items():
            urdf = subprocess.run(["rosrun", "pomdp_rl", "urdf", "--task", source], capture_output=True, text=True,
                                  check=True).stdout
            rospy.set_param(f"/{task}/robot_description", urdf)
            cls.nodes.start("pomdp_rl", "sim_node", "sim", f"/{task}", params={"task": source, "lockstep": False},
                            remaps=[("/tf", f"/{task}/tf"), ("/tf_static", f"/{task}/tf_static"),
                                    ("/clock", f"/{task}/clock")])
            cls.nodes.start("robot_state_publisher", "robot_state_publisher", "robot_state_publisher", f"/{task}",
                            remaps=[("joint_states", "sim/joint_states"), ("/tf", f"/{task}/rsp/tf"),
                                    ("/tf_static", f"/{task}/rsp/tf_static")])
        cls.sim, cls.rsp = {}, {}
        for task in cls.tasks:
            sim, rsp = Recorder(), Recorder()
            rospy.Subscriber(f"/{task}/tf", TFMessage, sim.on_tf(sim.transforms), queue_size=10000)
            rospy.Subscriber(f"/{task}/tf_static", TFMessage, sim.on_tf(sim.static), queue_size=100)
            rospy.Subscriber(f"/{task}/rsp/tf", TFMessage, rsp.on_tf(rsp.transforms), queue_size=10000)
            rospy.Subscriber(f"/{task}/rsp/tf_static", TFMessage, rsp.on_tf(rsp.static), queue_size=100)
            rospy.Subscriber(f"/{task}/sim/odometry", Odometry, sim.on_odometry, queue_size=10000)
            cls.sim[task], cls.rsp[task] = sim, rsp
        deadline = rospy.get_time() + 60
        while rospy.get_time() < deadline and not all(cls.rsp[t].stamps() >= STEPS for t in cls.tasks):
            rospy.sleep(0.2)
        for recorder in list(cls.sim.values()) + list(cls.rsp.values()):
            recorder.stop()

    @classmethod
    def tearDownClass(cls):
        cls.nodes.stop()

    def compare(self, task, sim, rsp):
        common = sorted(set(sim) & set(rsp))
        largest = max((abs(a - b) for k in common for a, b in zip(sim[k], rsp[k])), default=math.nan)
        return common, largest

    def test_robot_state_publisher_gives_the_simulators_transforms(self):
        for task in self.tasks:
            sim, rsp = self.sim[task], self.rsp[task]
            with sim.lock, rsp.lock:
                common, largest = self.compare(task, sim.transforms, rsp.transforms)
                stamps = {k[0] for k in common}
                rsp_frames = {k[1:] for k in rsp.transforms}
                sim_frames = {k[1:] for k in sim.transforms}
            self.assertGreaterEqual(len(stamps), STEPS, task)
            # every frame robot_state_publisher moves, the simulator moves too (Ant's root besides)
            self.assertLessEqual(rsp_frames, sim_frames, task)
            self.assertLess(largest, TOLERANCE, task)
            print(f"{task}: {len(common)} transforms at {len(stamps)} stamps, largest difference {largest:.2g}")

    def test_the_fixed_transforms_are_published_alike(self):
        for task in self.tasks:
            sim, rsp = self.sim[task], self.rsp[task]
            with sim.lock, rsp.lock:
                sim_static = {k[1:]: v for k, v in sim.static.items()}
                rsp_static = {k[1:]: v for k, v in rsp.static.items()}
            self.assertEqual(set(sim_static), set(rsp_static), task)
            for key, value in sim_static.items():
                for a, b in zip(value, rsp_static[key]):
                    self.assertAlmostEqual(a, b, delta=TOLERANCE, msg=(task, key))

    def test_a_floating_root_is_its_odometry(self):
        # A floating root is the transform from world that the simulator publishes and
        # robot_state_publisher, which has no joint for it, does not.
        floating = 0
        for task in self.tasks:
            sim, rsp = self.sim[task], self.rsp[task]
            with sim.lock, rsp.lock:
                roots = {k[1:] for k in sim.transforms if k[1] == "world"} - {k[1:] for k in rsp.transforms}
                if not roots:
                    continue
                self.assertEqual(len(roots), 1, (task, roots))
                root = roots.pop()
                poses = {k[0]: v for k, v in sim.transforms.items() if k[1:] == root}
                odometry = dict(sim.odometry)
            floating += 1
            common = sorted(set(poses) & set(odometry))
            self.assertGreater(len(common), STEPS // 2, task)
            for stamp in common:
                p, q = odometry[stamp].pose.pose.position, odometry[stamp].pose.pose.orientation
                sign = 1.0 if q.w >= 0 else -1.0
                for a, b in zip(poses[stamp], [p.x, p.y, p.z, sign * q.w, sign * q.x, sign * q.y, sign * q.z]):
                    self.assertAlmostEqual(a, b, delta=1e-12, msg=task)
            print(f"{task}: root {root[1]} is its odometry at {len(common)} stamps")
        self.assertGreater(floating, 0, "no task with a floating root was compared")

    def test_joint_states_carry_the_applied_torques(self):
        # Hopper's motors have gear 200: a held command of (0.5, -0.5, 0.25) applies 100, -100 and
        # 50 on the thigh, leg and foot joints, and nothing on the root's.
        states = []
        sub = rospy.Subscriber("/hopper/sim/joint_states", JointState, states.append, queue_size=1000)
        pub = rospy.Publisher("/hopper/command", Float64MultiArray, queue_size=10)
        deadline = rospy.get_time() + 20
        while rospy.get_time() < deadline and not any(s.effort and s.effort[3] != 0 for s in states):
            if pub.get_num_connections() > 0:
                pub.publish(Float64MultiArray(data=[0.5, -0.5, 0.25]))
            rospy.sleep(0.05)
        sub.unregister()
        applied = [list(s.effort) for s in states if s.effort and s.effort[3] != 0]
        self.assertTrue(applied, "no joint state with an applied torque")
        self.assertEqual(list(states[-1].name), ["rootx", "rootz", "rooty", "thigh_joint", "leg_joint", "foot_joint"])
        for value, expected in zip(applied[-1], [0, 0, 0, 100, -100, 50]):
            self.assertAlmostEqual(value, expected, places=9)


if __name__ == "__main__":
    rostest.rosrun("pomdp_rl", "urdf", UrdfTest)
