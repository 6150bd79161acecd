#!/usr/bin/env python3
"""launch/drive.launch on a real roscore: a short TD3 run trained and exported with the tools, its
policy file run by policy_node, whose std_msgs/Float64MultiArray commands drive sim_node, which
starts, resets and counts the episodes itself. In lockstep the episodes are play's: equal lengths,
returns to 1e-3 relative; in real time the launch runs the episodes it was asked for and ends; a
second publisher on the command topic stops the run, named."""
import re
import shutil
import tempfile
import threading
import time
import unittest

import bounded
import rospy
import rostest
from pomdp_rl.msg import Observation
from std_msgs.msg import Float64MultiArray

EPISODES = 3
TRAIN = ["--task", "hopper", "--algo", "td3", "--seed", "3", "--steps", "1000", "--quiet",
         "--set=start_steps=300", "--set=update_after=300", "--set=eval_every=1000", "--set=eval_episodes=1"]
EPISODE_LINE = re.compile(r"sim: (\w+) episode (\d+): return (\S+), length (\d+)")


def tool(name, *args, timeout=300):
    return bounded.run(["rosrun", "pomdp_rl", name] + list(args), timeout=timeout)


def drive(*args, timeout=240):
    return bounded.run(["roslaunch", "pomdp_rl", "drive.launch"] + list(args), timeout=timeout)


class DriveTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("drive_test")
        cls.tmp = tempfile.mkdtemp(prefix="pomdp_rl_drive_")
        cls.run_dir, cls.file = cls.tmp + "/run", cls.tmp + "/hopper.policy"
        trained = tool("train", "--out", cls.run_dir, *TRAIN)
        assert trained.returncode == 0, trained.stdout + trained.stderr
        exported = tool("export", cls.run_dir, "--out", cls.file)
        assert exported.returncode == 0, exported.stdout + exported.stderr

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def episodes_of(self, output):
        return [(role, int(e), float(r), int(n)) for role, e, r, n in EPISODE_LINE.findall(output)]

    def test_in_lockstep_the_policy_earns_the_returns_of_play(self):
        played = tool("play", self.run_dir, "--episodes", str(EPISODES))
        self.assertEqual(played.returncode, 0, played.stderr)
        expected = [(float(r), int(n)) for r, n in re.findall(r"return (\S+), (\d+) steps", played.stdout)]
        self.assertEqual(len(expected), EPISODES, played.stdout)

        r = drive("policy:=" + self.file, "task:=hopper", "seed:=3", "episodes:=%d" % EPISODES)
        output = r.stdout + r.stderr
        self.assertEqual(r.returncode, 0, output[-3000:])
        got = self.episodes_of(output)
        self.assertEqual([g[:2] for g in got], [("eval", e) for e in range(EPISODES)], output[-3000:])
        self.assertIn("sim: %d episodes done: mean return" % EPISODES, output)
        self.assertNotIn("rejected", output)
        for (r_play, n_play), (_, _, r_graph, n_graph) in zip(expected, got):
            self.assertEqual(n_graph, n_play, (expected, got))
            # Eigen (double) against libtorch (float32) arithmetic: actions agree to ~1e-7
            self.assertAlmostEqual(r_graph, r_play, delta=1e-3 * max(1.0, abs(r_play)), msg=(expected, got))

    def test_in_real_time_it_runs_the_episodes_it_was_asked_for(self):
        r = drive("policy:=" + self.file, "task:=hopper", "seed:=3", "episodes:=2", "lockstep:=false")
        output = r.stdout + r.stderr
        self.assertEqual(r.returncode, 0, output[-3000:])
        got = self.episodes_of(output)
        self.assertEqual([g[:2] for g in got], [("eval", 0), ("eval", 1)], output[-3000:])
        self.assertTrue(all(n > 0 for _, _, _, n in got), got)

    def test_a_second_publisher_of_commands_stops_the_run_naming_it(self):
        stop = threading.Event()

        started = threading.Event()
        sub = rospy.Subscriber("/sim/observation", Observation, lambda o: o.step >= 2 and started.set())

        def intrude():  # zero commands, once the policy's have driven the first steps
            pub = rospy.Publisher("/command", Float64MultiArray, queue_size=10)
            while not stop.is_set():
                if started.is_set() and pub.get_num_connections() > 0:
                    pub.publish(Float64MultiArray(data=[0.0, 0.0, 0.0]))
                time.sleep(0.01)
            pub.unregister()

        thread = threading.Thread(target=intrude)
        thread.start()
        try:
            r = drive("policy:=" + self.file, "task:=hopper", "seed:=3", "episodes:=1000")
        finally:
            stop.set()
            thread.join()
            sub.unregister()
        output = r.stdout + r.stderr
        self.assertIn("/command: a second publisher, %s, besides /policy" % rospy.get_name(), output)
        self.assertIn("pomdp_rl graph exit code 1", output)


if __name__ == "__main__":
    rostest.rosrun("pomdp_rl", "drive", DriveTest)
