#!/usr/bin/env python3
"""rosrun pomdp_rl replay: a bag of a short run plays to its end and the replay exits 0 without
roslaunch's red "REQUIRED process has died"; /clock is the bag's own, once per recorded message
to its last (not a second clock from rosbag play --clock; the first may go before this test's
subscriber is connected); /use_sim_time is as it was before; bad input exits 2."""
import shutil
import tempfile
import threading
import unittest

import bounded
import rosbag
import rospy
import rostest
from rosgraph_msgs.msg import Clock


def run(*args, timeout=180):
    return bounded.run(["rosrun", "pomdp_rl"] + list(args), timeout=timeout)


class ReplayTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("replay_test")
        cls.tmp = tempfile.mkdtemp(prefix="pomdp_rl_replay_")
        made = run("experiment", "mode:=random", "task:=hopper", "steps:=150", "seed:=2", "out:=" + cls.tmp + "/run")
        assert made.returncode == 0, made.stdout[-3000:] + made.stderr[-3000:]
        cls.bag = cls.tmp + "/run/run.bag"
        with rosbag.Bag(cls.bag) as bag:
            cls.recorded = [m.clock.to_nsec() for _, m, _ in bag.read_messages(topics=["/clock"])]

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_the_bag_plays_to_its_end_with_one_clock_and_use_sim_time_as_it_was(self):
        rospy.set_param("/use_sim_time", False)
        clocks, lock = [], threading.Lock()

        def count(message):
            with lock:
                clocks.append(message.clock.to_nsec())

        subscriber = rospy.Subscriber("/clock", Clock, count, queue_size=10000)
        rospy.sleep(1.0)
        r = run("replay", self.bag, "rviz:=false", "rate:=4")
        rospy.sleep(1.0)
        subscriber.unregister()
        self.assertEqual(r.returncode, 0, r.stdout[-3000:] + r.stderr[-3000:])
        self.assertIn("replay: the bag has ended", r.stdout)
        self.assertNotIn("REQUIRED process", r.stdout + r.stderr)
        self.assertIs(rospy.get_param("/use_sim_time"), False)
        # What came is the bag's clock alone: each stamp once and in order, none the bag does not
        # hold (a second clock, rosbag play's --clock beside the bag's own, would bring them), and
        # it ran to the bag's end. Not every message must come: on a loaded machine this
        # subscriber's connection may come up after the first messages (rosbag play publishes
        # 0.2 s after it advertises; CI once missed 5 of 154 at the start), and CI once missed
        # the 26th message alone, with the ones around it received. (A subscriber that falls
        # behind can lose messages where the publisher's outgoing queue is full: roscpp drops the
        # oldest. Whether that was the cause here was not shown.)
        self.assertGreater(len(self.recorded), 150)
        with lock:
            received = list(clocks)
        self.assertEqual(received, sorted(set(received)), "a stamp twice, or out of order")
        self.assertLessEqual(set(received), set(self.recorded), "stamps the bag does not hold: a second clock")
        self.assertGreaterEqual(len(received), 0.9 * len(self.recorded),
                                f"{len(received)} of the bag's {len(self.recorded)} clock messages came")
        self.assertIn(received[-1], self.recorded[-10:], "the clock stopped before the bag's end")

    def test_bad_input_exits_2(self):
        for args, message in (((self.tmp + "/no_such.bag",), "replay: bag: cannot read"),
                              ((self.bag, "colour:=red"), "replay: unknown argument 'colour' (known: rate, rviz,"),
                              ((self.bag, "clock:=true"), "bag and clock: set by replay itself")):
            r = run("replay", *args)
            self.assertEqual(r.returncode, 2, args)
            self.assertIn(message, r.stderr, args)


if __name__ == "__main__":
    rostest.rosrun("pomdp_rl", "replay", ReplayTest)
