#!/usr/bin/env python3
"""sim_node on a real roscore: each action advances exactly one step, a malformed action is
rejected without advancing, the robot is published for rviz, and bad parameters fail clearly."""
import math
import os
import queue
import subprocess
import tempfile
import unittest

import bounded
import rospy
import rostest
from pomdp_rl.msg import Action, Observation
from pomdp_rl.srv import Describe, Reset
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, String
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import MarkerArray



def tool(name):
    return ["rosrun", "pomdp_rl", name]


class SimTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("sim_test")
        rospy.wait_for_service("/sim/describe", 30)
        cls.describe = rospy.ServiceProxy("/sim/describe", Describe)()
        cls.reset = rospy.ServiceProxy("/sim/reset", Reset)
        cls.observations, cls.rejections = queue.Queue(), queue.Queue()
        cls.joints, cls.markers, cls.tf = queue.Queue(), queue.Queue(), queue.Queue()
        rospy.Subscriber("/sim/observation", Observation, cls.observations.put, queue_size=100)
        rospy.Subscriber("/sim/rejected", String, cls.rejections.put, queue_size=100)
        rospy.Subscriber("/sim/joint_states", JointState, cls.joints.put, queue_size=100)
        rospy.Subscriber("/sim/markers", MarkerArray, cls.markers.put, queue_size=100)
        rospy.Subscriber("/tf", TFMessage, cls.tf.put, queue_size=100)
        cls.actions = rospy.Publisher("/agent/action", Action, queue_size=100)
        while cls.actions.get_num_connections() == 0:
            rospy.sleep(0.05)
        rospy.sleep(0.5)  # the subscribers above connect too

    def send(self, episode, step, torques):
        a = Action()
        a.episode, a.step, a.evaluation, a.torques = episode, step, False, torques
        self.actions.publish(a)

    def assert_nothing_arrives(self, q, seconds=0.7):
        with self.assertRaises(queue.Empty):
            q.get(timeout=seconds)

    def test_describe_gives_the_task_spec(self):
        d = self.describe
        self.assertEqual(d.task, "hopper")
        self.assertEqual(len(d.entry_names), 11)
        self.assertEqual(list(d.entry_kinds)[:5], [0] * 5)  # positions first, then velocities
        self.assertEqual(list(d.entry_kinds)[5:], [1] * 6)
        self.assertEqual((list(d.action_low), list(d.action_high)), ([-1.0] * 3, [1.0] * 3))
        self.assertEqual((d.frame_skip, d.max_episode_steps, d.lockstep), (4, 1000, True))
        self.assertAlmostEqual(d.dt, 0.008)

    def test_lockstep_rejects_malformed_actions_without_advancing(self):
        episode = self.reset(False).episode
        first = self.observations.get(timeout=5)
        self.assertEqual((first.episode, first.step), (episode, 0))
        for torques, step, why in (([0.1, 0.2], 0, "torques has 2 values"), ([0.0, math.nan, 0.0], 0, "not finite"),
                                   ([0.0, 0.0, 0.0], 7, "answers no observation")):
            self.send(episode, step, torques)
            self.assertIn(why, self.rejections.get(timeout=5).data)
            self.assert_nothing_arrives(self.observations)
        for step in range(3):  # now well-formed: one observation each, the next step
            self.send(episode, step, [0.5, -0.5, 0.25])
            o = self.observations.get(timeout=5)
            self.assertEqual((o.episode, o.step, o.evaluation), (episode, step + 1, False))
            self.assertAlmostEqual(o.header.stamp.to_sec(), 0.008 * (step + 1) + self.stamp_offset(first), places=6)
        self.assert_nothing_arrives(self.observations)  # exactly one per action
        self.assertTrue(self.rejections.empty())

    def test_lockstep_takes_effort_commands_checked_as_actions(self):
        # std_msgs/Float64MultiArray on /command answers the observation that awaits an answer.
        commands = rospy.Publisher("/command", Float64MultiArray, queue_size=100)
        while commands.get_num_connections() == 0:
            rospy.sleep(0.05)
        rospy.sleep(0.3)  # the connection itself follows the registration
        while not self.observations.empty():  # what earlier tests left
            self.observations.get_nowait()
        episode = self.reset(False).episode
        first = self.observations.get(timeout=5)
        self.assertEqual((first.episode, first.step), (episode, 0))
        for data, why in (([0.1, 0.2], "command data has 2 values; hopper takes 3"),
                          ([0.0, math.nan, 0.0], "command data[1] is not finite")):
            commands.publish(Float64MultiArray(data=data))
            self.assertIn(why, self.rejections.get(timeout=5).data)
            self.assert_nothing_arrives(self.observations)
        for step in range(3):  # well-formed: one observation each, the next step
            commands.publish(Float64MultiArray(data=[0.5, -0.5, 0.25]))
            o = self.observations.get(timeout=5)
            self.assertEqual((o.episode, o.step, o.evaluation), (episode, step + 1, False))
        self.assert_nothing_arrives(self.observations)
        self.assertTrue(self.rejections.empty())
        commands.unregister()

    def stamp_offset(self, first):
        return first.header.stamp.to_sec()

    def test_the_robot_is_published_for_rviz(self):
        episode = self.reset(False).episode
        self.observations.get(timeout=5)
        self.send(episode, 0, [0.0, 0.0, 0.0])
        self.observations.get(timeout=5)
        joints = self.joints.get(timeout=5)
        self.assertEqual(list(joints.name), ["rootx", "rootz", "rooty", "thigh_joint", "leg_joint", "foot_joint"])
        # The URDF's tree: the moving joints' child frames on /tf (leg and foot hang from their
        # joints' anchor links by fixed joints, on /tf_static)
        frames = {(t.header.frame_id, t.child_frame_id) for t in self.tf.get(timeout=5).transforms}
        self.assertEqual(frames, {("world", "rootx_link"), ("rootx_link", "rootz_link"), ("rootz_link", "torso"),
                                  ("torso", "thigh"), ("thigh", "leg_joint_link"), ("leg", "foot_joint_link")})
        static = rospy.wait_for_message("/tf_static", TFMessage, timeout=5)
        self.assertEqual({(t.header.frame_id, t.child_frame_id) for t in static.transforms},
                         {("leg_joint_link", "leg"), ("foot_joint_link", "foot")})
        self.assertEqual(len(joints.effort), 6)
        markers = self.markers.get(timeout=5).markers
        self.assertGreaterEqual(len(markers), 5)
        self.assertTrue(all(m.header.frame_id == "world" for m in markers))

    def test_bad_parameters_fail_naming_the_field(self):
        for command, field in ((tool("sim_node") + ["__name:=bad_sim", "_task:=hoper"], "task:"),
                               (tool("sim_node") + ["__name:=bad_sim2", "_reward:=avg:0"], "reward:"),
                               (tool("degradation_chain") + ["__name:=bad_chain", "_variant:=rv+blur"], "variant:"),
                               (tool("degradation_chain") + ["__name:=bad_chain2", "_variant:=flk:p=1.5"], "flk:p must be in [0, 1]")):
            r = bounded.run(command, timeout=60)
            self.assertEqual(r.returncode, 2, (command, r.stdout, r.stderr))
            self.assertIn(field, r.stdout + r.stderr, command)

    def test_an_agent_of_another_task_is_refused(self):
        with tempfile.TemporaryDirectory() as out:
            r = bounded.run(tool("agent_node") + ["__name:=wrong_agent", "_task:=walker2d", "_out:=" + out + "/run",
                             "_observation_timeout:=10"], timeout=60)
            self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
            self.assertIn("task: the simulator runs hopper", r.stdout + r.stderr)
            self.assertFalse(os.path.exists(out + "/run/config.yaml"))

    def test_a_dead_agent_times_the_simulator_out(self):
        sim = subprocess.Popen(tool("sim_node") + ["__ns:=/dead_agent", "_action_timeout:=1.0"],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        rospy.wait_for_service("/dead_agent/sim/reset", 30)
        rospy.ServiceProxy("/dead_agent/sim/reset", Reset)(False)  # and then no action comes
        output, _ = sim.communicate(timeout=30)
        self.assertEqual(sim.returncode, 1, output)
        self.assertIn("no action on agent/action (nor command on /dead_agent/command) for the train observation of episode 0 step 0", output)

    def test_a_missing_simulator_stops_the_agent(self):
        r = bounded.run(tool("agent_node") + ["__ns:=/no_sim", "_out:=/tmp/pomdp_rl_no_sim", "_observation_timeout:=1"], timeout=60)
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn("is sim_node running?", r.stdout + r.stderr)
        self.assertFalse(os.path.exists("/tmp/pomdp_rl_no_sim"))


if __name__ == "__main__":
    rostest.rosrun("pomdp_rl", "sim", SimTest)
