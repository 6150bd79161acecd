#!/usr/bin/env python3
"""The deployed policy fails safe, on a real roscore: a relay (this test) publishes a Hopper's
joint states at 125 Hz, stamped by the wall clock as a robot's driver stamps them, then holds them
back 0.3 s, stops them and restarts them. Two policy nodes read them: one whose fault action holds
the last command, one that damps each actuated joint (-0.5 x its velocity). Each fault (stale
input, the watchdog's timeout, ~enable false) is named in the log and gives the fault action on
/command; good input again ramps from the fault's command to the policy's over ramp_time, logged;
a watchdog gap and ~reset start the observer's episode anew; /diagnostics says the fault at 1 Hz.
Bad parameters (max_age, fault_action, ramp_time, damp_gain, damp without joint states) are
refused at start, naming the parameter."""
import subprocess
import tempfile
import threading
import time
import unittest

import bounded
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import SetBool, Trigger

JOINTS = ["rootx", "rootz", "rooty", "thigh_joint", "leg_joint", "foot_joint"]
POSITIONS = [0.0, 1.25, 0.0, 0.0, 0.0, 0.0]
VELOCITIES = [0.1, 0.0, 0.2, 1.0, -2.0, 0.5]  # the actuated joints: thigh, leg, foot
DAMP_GAIN = 0.5
RAMP = 0.5


def tool(name, *args):
    return bounded.run(["rosrun", "pomdp_rl", name] + list(args), timeout=300)


class Relay:
    """Joint states at 125 Hz: live (stamped now), late (stamped 0.3 s before now) or stopped."""

    def __init__(self):
        self.mode = "stopped"
        self.pub = rospy.Publisher("/robot/joint_states", JointState, queue_size=100)
        threading.Thread(target=self.loop, daemon=True).start()

    def loop(self):
        while not rospy.is_shutdown():
            if self.mode != "stopped":
                m = JointState(name=JOINTS, position=POSITIONS, velocity=VELOCITIES, effort=[0.0] * 6)
                m.header.stamp = rospy.Time.now() - rospy.Duration(0.3 if self.mode == "late" else 0.0)
                self.pub.publish(m)
            time.sleep(0.008)


class FailSafeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("fail_safe_test")
        cls.lock = threading.Lock()
        cls.logs, cls.commands, cls.diagnostics = [], {"hold": [], "damp": []}, []
        rospy.Subscriber("/rosout", Log, lambda m: cls.record(cls.logs, (m.name, m.msg)), queue_size=1000)
        for name in cls.commands:
            rospy.Subscriber(f"/{name}/command", Float64MultiArray,
                             lambda m, n=name: cls.record(cls.commands[n], (time.time(), list(m.data))), queue_size=1000)
        rospy.Subscriber("/diagnostics", DiagnosticArray, lambda m: cls.record(cls.diagnostics, m), queue_size=100)
        cls.tmp = tempfile.mkdtemp(prefix="pomdp_rl_fail_safe_")
        trained = tool("train", "--task", "hopper", "--algo", "td3", "--steps", "400", "--quiet", "--set=start_steps=100",
                       "--set=update_after=100", "--set=eval_every=400", "--set=eval_episodes=1", "--out", cls.tmp + "/run")
        assert trained.returncode == 0, trained.stdout + trained.stderr
        exported = tool("export", cls.tmp + "/run", "--out", cls.tmp + "/hopper.policy")
        assert exported.returncode == 0, exported.stdout + exported.stderr
        cls.nodes = []
        for name, action in (("hold", "hold"), ("damp", "damp")):
            cls.nodes.append(subprocess.Popen(
                ["rosrun", "pomdp_rl", "policy_node", f"__name:={name}", f"_policy:={cls.tmp}/hopper.policy",
                 "_input:=joint_states", "_joint_states_topic:=/robot/joint_states", f"_command_topic:=/{name}/command",
                 f"_action_topic:=/{name}/action", f"_fault_action:={action}", f"_damp_gain:={DAMP_GAIN}",
                 f"_ramp_time:={RAMP}", "_timeout:=0.3"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        for name in ("hold", "damp"):
            rospy.wait_for_service(f"/{name}/reset", timeout=60)
        cls.relay = Relay()

    @classmethod
    def tearDownClass(cls):
        for node in cls.nodes:
            node.terminate()
            node.wait(timeout=30)

    @classmethod
    def record(cls, into, item):
        with cls.lock:
            into.append(item)

    def logged(self, node, text, since):
        with self.lock:
            return [msg for name, msg in self.logs[since:] if name == "/" + node and text in msg]

    def commands_between(self, node, start, end):
        with self.lock:
            return [data for t, data in self.commands[node] if start <= t <= end]

    def status(self, node, since):
        with self.lock:
            found = [s for array in self.diagnostics[since:] for s in array.status if s.name.startswith("/" + node)]
        return found[-1] if found else None

    def phase(self, mode, seconds):
        """Runs the relay in `mode` for `seconds`; returns (start, end, log index, diagnostics index)."""
        with self.lock:
            logs, diagnostics = len(self.logs), len(self.diagnostics)
        self.relay.mode = mode
        start = time.time()
        time.sleep(seconds)
        return start, time.time(), logs, diagnostics

    def test_faults_ramps_and_diagnostics(self):
        start, end, _, diag = self.phase("live", 2.5)
        live = self.commands_between("hold", end - 0.5, end)
        self.assertGreater(len(live), 20, "commands at the input's rate")
        acting = live[-1]
        status = self.status("hold", diag)
        self.assertEqual((status.level, status.message), (DiagnosticStatus.OK, "acting"))
        print("rostopic echo /hold/command (live):", live[-1])
        print("rostopic echo /diagnostics (live):", status.message, [(v.key, v.value) for v in status.values])

        # Held back 0.3 s: stale by max_age (3 control periods, 0.024 s), the fault action on /command.
        start, end, logs, diag = self.phase("late", 1.5)
        for node in ("hold", "damp"):
            self.assertTrue(self.logged(node, "fault: stale input (input stamped", logs), node)
        held = self.commands_between("hold", start + 0.2, end)
        self.assertGreater(len(held), 20)
        self.assertTrue(all(c == acting for c in held), "hold: the last command while the input is stale")
        damped = self.commands_between("damp", start + 0.2, end)
        expected = [max(-1.0, min(1.0, -DAMP_GAIN * v)) for v in VELOCITIES[3:]]
        self.assertTrue(damped and all(c == expected for c in damped), f"damp: {damped[-1:]} against {expected}")
        status = self.status("hold", diag)
        self.assertEqual(status.level, DiagnosticStatus.ERROR)
        self.assertIn("stale input", status.message)
        print("rostopic echo /damp/command (stale):", damped[-1])
        print("rostopic echo /diagnostics (stale):", status.message)

        # Good input again: a ramp from the fault's command to the policy's, logged.
        start, end, logs, _ = self.phase("live", 2.0)
        for node in ("hold", "damp"):
            self.assertTrue(self.logged(node, "input back after stale input: ramping from the fault's command", logs))
        ramp = self.commands_between("damp", start, start + RAMP)
        after = self.commands_between("damp", start + RAMP + 0.2, end)
        self.assertTrue(after, "commands after the ramp")
        target = after[-1]
        inside = [c for c in ramp if all(min(e, t) - 1e-9 <= x <= max(e, t) + 1e-9 for x, e, t in zip(c, expected, target))
                  and c != expected and c != target]
        self.assertGreater(len(inside), 5, f"the ramp's commands lie between {expected} and {target}: {ramp[:3]}")
        print("rostopic echo /damp/command (ramp):", inside[len(inside) // 2])

        # Stopped: the watchdog's timeout; restarted: the observer starts a new episode.
        start, end, logs, diag = self.phase("stopped", 1.5)
        self.assertTrue(self.logged("hold", "fault: timeout (no input for more than", logs))
        self.assertEqual(self.status("hold", diag).level, DiagnosticStatus.ERROR)
        start, end, logs, diag = self.phase("live", 1.5)
        self.assertTrue(self.logged("hold", "input back after timeout: ramping", logs),
                        [m for n, m in self.logs[logs - 5:] if n == "/hold"])
        self.assertTrue(self.logged("hold", "a watchdog gap: the observer (none) starts a new episode", logs))

        # The services.
        logs = len(self.logs)
        reply = rospy.ServiceProxy("/hold/reset", Trigger)()
        self.assertTrue(reply.success)
        time.sleep(0.3)
        self.assertTrue(self.logged("hold", "~reset: the observer (none) starts a new episode", logs))
        rospy.ServiceProxy("/damp/enable", SetBool)(False)
        start, end, logs, diag = self.phase("live", 1.5)
        disabled = self.commands_between("damp", start + 0.2, end)
        self.assertTrue(disabled and all(c == expected for c in disabled), "disabled: the fault action")
        self.assertEqual(self.status("damp", diag).level, DiagnosticStatus.WARN)
        logs = len(self.logs)
        rospy.ServiceProxy("/damp/enable", SetBool)(True)
        time.sleep(1.0)
        self.assertTrue(self.logged("damp", "~enable true: ramping", logs))

    def test_bad_parameters_are_refused_at_start(self):
        for i, (extra, message) in enumerate(((["_max_age:=-1.0"], "max_age: must be >= 0 seconds"),
                               (["_fault_action:=brake"], "fault_action: 'brake'; allowed: zero, hold, damp"),
                               (["_ramp_time:=-0.5"], "ramp_time: must be >= 0 seconds"),
                               (["_input:=joint_states", "_fault_action:=damp", "_damp_gain:=-1.0"],
                                "damp_gain: must be >= 0"),
                               (["_fault_action:=damp"], "fault_action: damp needs the joints' velocities"))):
            # A node name each: a private parameter stays on the parameter server after its node.
            base = ["rosrun", "pomdp_rl", "policy_node", f"__name:=bad{i}", f"_policy:={self.tmp}/hopper.policy",
                    f"_command_topic:=/bad{i}/command", f"_action_topic:=/bad{i}/action"]
            result = bounded.run(base + extra, timeout=60)
            self.assertNotEqual(result.returncode, 0, extra)
            self.assertIn(message, result.stdout + result.stderr, extra)


if __name__ == "__main__":
    rostest.rosrun("pomdp_rl", "fail_safe", FailSafeTest)
