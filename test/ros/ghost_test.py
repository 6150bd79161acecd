#!/usr/bin/env python3
"""The ghost is the robot posed from what the agent sees. Short Hopper runs through the graph with
ghost:=true (random actions), each bag read back, agent/ghost_markers against sim/markers at the
same stamps:
- RV removes only velocities: the ghost is the true robot, marker for marker, to float rounding;
- RN (sigma 0.1): the torso (whose centre is the root's hinge) keeps the true x (taken from the
  true state) and is off by N(0, 0.1^2) in z (rootz's noise) and in pitch (rooty's noise);
- FLK: on a flickered step (the observation all zeros) the ghost lies at zero joint positions, the
  torso on the floor (rootz has ref 1.25) at the true x, the same pose every time; on the other
  steps it is the robot."""
import math
import shutil
import tempfile
import unittest

import bounded
import rosbag
import rospy
import rostest

TORSO = 1  # marker id of the torso's cylinder (0 is the floor, which the ghost leaves out)


def run(tmp, variant, steps):
    out = "%s/%s" % (tmp, variant.split(":")[0])
    r = bounded.run(["rosrun", "pomdp_rl", "experiment", "mode:=random", "task:=hopper", "variant:=" + variant,
                     "steps:=%d" % steps, "seed:=4", "ghost:=true", "out:=" + out], timeout=240)
    frames = {"/sim/markers": {}, "/agent/ghost_markers": {}, "/agent/observation": {}, "/sim/joint_states": {}}
    with rosbag.Bag(out + "/run.bag") as bag:
        for topic, m, _ in bag.read_messages(topics=list(frames)):
            stamp = m.markers[0].header.stamp if topic.endswith("markers") else m.header.stamp
            frames[topic][stamp.to_nsec()] = m
    return r, frames


def position(m):
    return (m.pose.position.x, m.pose.position.y, m.pose.position.z)


def quat(m):
    o = m.pose.orientation
    return (o.w, o.x, o.y, o.z)


def pitch_between(a, b):
    """The angle about y of the rotation a * conj(b) (both (w, x, y, z))."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b[0], -b[1], -b[2], -b[3]
    w = aw * bw - ax * bx - ay * by - az * bz
    y = aw * by - ax * bz + ay * bw + az * bx
    return 2 * math.atan2(y, w)


class GhostTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="pomdp_rl_ghost_")
        cls.runs = {variant: run(cls.tmp, variant, steps)
                    for variant, steps in (("rv", 600), ("rn:sigma=0.1", 3000), ("flk:p=0.3", 1500))}

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def paired(self, variant):
        r, frames = self.runs[variant]
        self.assertEqual(r.returncode, 0, r.stdout[-3000:] + r.stderr[-2000:])
        truth, ghost = frames["/sim/markers"], frames["/agent/ghost_markers"]
        self.assertTrue(set(ghost) <= set(truth), "a ghost at a stamp with no true markers")
        self.assertGreaterEqual(len(ghost), 0.95 * len(truth), "ghost frames %d of %d" % (len(ghost), len(truth)))
        return [(stamp, truth[stamp], ghost[stamp]) for stamp in sorted(ghost)], frames

    def assert_is_the_robot(self, true_frame, ghost_frame):
        by_id = {m.id: m for m in true_frame.markers}
        self.assertEqual(len(ghost_frame.markers), len(true_frame.markers) - 1)  # no floor
        for g in ghost_frame.markers:
            t = by_id[g.id]
            for a, b in zip(position(g) + quat(g), position(t) + quat(t)):
                self.assertAlmostEqual(a, b, delta=1e-9)
            self.assertEqual((g.type, g.scale.x, g.scale.y, g.scale.z), (t.type, t.scale.x, t.scale.y, t.scale.z))

    def test_under_rv_the_ghost_is_the_robot(self):
        pairs, _ = self.paired("rv")
        self.assertGreater(len(pairs), 50)
        for _, true_frame, ghost_frame in pairs:
            self.assert_is_the_robot(true_frame, ghost_frame)
        g = pairs[0][2].markers[0]
        self.assertAlmostEqual(g.color.a, 0.4, places=6)
        self.assertEqual((round(g.color.r, 3), round(g.color.g, 3), round(g.color.b, 3)), (0.2, 0.6, 1.0))
        self.assertEqual(g.ns, "ghost")

    def test_under_rn_the_torso_is_off_by_the_noise(self):
        pairs, _ = self.paired("rn:sigma=0.1")
        self.assertGreater(len(pairs), 400)
        dx, dz, dpitch = [], [], []
        for _, true_frame, ghost_frame in pairs:
            t = next(m for m in true_frame.markers if m.id == TORSO)
            g = next(m for m in ghost_frame.markers if m.id == TORSO)
            dx.append(g.pose.position.x - t.pose.position.x)
            dz.append(g.pose.position.z - t.pose.position.z)
            dpitch.append(pitch_between(quat(g), quat(t)))
        self.assertLess(max(abs(x) for x in dx), 1e-9)  # x: the true state's
        n = len(dz)
        for name, d in (("z", dz), ("pitch", dpitch)):
            mean = sum(d) / n
            sd = math.sqrt(sum((x - mean) ** 2 for x in d) / n)
            mean_abs = sum(abs(x) for x in d) / n
            self.assertLess(abs(mean), 4 * 0.1 / math.sqrt(n), name)
            self.assertAlmostEqual(sd, 0.1, delta=0.01, msg=name)
            self.assertAlmostEqual(mean_abs, 0.1 * math.sqrt(2 / math.pi), delta=0.01, msg=name)
        # It jitters: consecutive frames differ by the noise, not by the robot's motion alone.
        steps = [abs(b - a) for a, b in zip(dz, dz[1:])]
        self.assertGreater(sum(steps) / len(steps), 0.08)

    def test_under_flk_the_ghost_collapses_on_flickered_steps(self):
        pairs, frames = self.paired("flk:p=0.3")
        observations, joints = frames["/agent/observation"], frames["/sim/joint_states"]
        flickered = [p for p in pairs if all(v == 0.0 for v in observations[p[0]].observation)]
        kept = [p for p in pairs if not all(v == 0.0 for v in observations[p[0]].observation)]
        self.assertGreater(len(flickered), 0.2 * len(pairs))
        self.assertGreater(len(kept), 0.5 * len(pairs))
        for _, true_frame, ghost_frame in kept:
            self.assert_is_the_robot(true_frame, ghost_frame)
        reference = None
        for stamp, _, ghost_frame in flickered:
            state = joints[stamp]
            rootx = state.position[state.name.index("rootx")]
            torso = next(m for m in ghost_frame.markers if m.id == TORSO)
            for a, b in zip(position(torso), (rootx, 0.0, 0.0)):
                self.assertAlmostEqual(a, b, delta=1e-9)
            pose = [(m.id, m.pose.position.x - rootx, m.pose.position.y, m.pose.position.z) + quat(m)
                    for m in ghost_frame.markers]
            if reference is None:
                reference = pose
            for a, b in zip(pose, reference):
                self.assertEqual(a[0], b[0])
                for x, y in zip(a[1:], b[1:]):
                    self.assertAlmostEqual(x, y, delta=1e-9)
        # Zero joint positions: every joint hinge is straight, so the leg's parts stand upright
        # under the torso, all at the true x (the foot lies along x).
        self.assertEqual(len(reference), 12)  # torso, thigh, leg, foot: a cylinder and two caps each
        for p in reference[:-3]:
            self.assertAlmostEqual(p[1], 0.0, delta=1e-9)


if __name__ == "__main__":
    rospy.init_node("ghost_test")
    rostest.rosrun("pomdp_rl", "ghost_graph", GhostTest)
