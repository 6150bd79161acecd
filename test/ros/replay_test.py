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
        # rosbag play publishes 0.2 s after it advertises: on a loaded machine this subscriber's
        # connection may come up after the first messages, and a message of the first few can be
        # lost while it does (CI once missed 5 of 154; 8 ms came, 16 ms did not, 24 ms did). What
        # came is the bag's clock, each stamp once and in order, every one after the start, to the
        # last: a second clock (rosbag play's --clock beside the bag's own) would bring stamps the
        # bag does not hold.
        self.assertGreater(len(self.recorded), 150)
        with lock:
            received = list(clocks)
        self.assertEqual(received, sorted(set(received)), "a stamp twice, or out of order")
        self.assertLessEqual(set(received), set(self.recorded), "stamps the bag does not hold: a second clock")
        missing = [i for i, stamp in enumerate(self.recorded) if stamp not in set(received)]
        self.assertLess(max(missing, default=-1), 20, f"clock messages missing after the start: {missing}")

    def test_bad_input_exits_2(self):
        for args, message in (((self.tmp + "/no_such.bag",), "replay: bag: cannot read"),
                              ((self.bag, "colour:=red"), "replay: unknown argument 'colour' (known: rate, rviz,"),
                              ((self.bag, "clock:=true"), "bag and clock: set by replay itself")):
            r = run("replay", *args)
            self.assertEqual(r.returncode, 2, args)
            self.assertIn(message, r.stderr, args)


if __name__ == "__main__":
    rostest.rosrun("pomdp_rl", "replay", ReplayTest)
