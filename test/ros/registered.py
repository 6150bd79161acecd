"""What the ROS tests take from the package rather than list themselves: the registries as the
train tool describes them (`train --describe`), and nodes started from a test for each
registered task, so that a new task is covered by every per-task test without an edit."""
import json
import subprocess

import roslaunch
import rospy


def describe():
    r = subprocess.run(["rosrun", "pomdp_rl", "train", "--describe"], capture_output=True, text=True, check=True)
    return json.loads(r.stdout)


def tasks():
    """{task name: its number of actions}, in the registry's order."""
    return {t["name"]: len(t["action_low"]) for t in describe()["tasks"]}


def robot_task_files():
    """{task name: task file} of the package's robots of one's own (robots/*/*.yaml): task files
    over models of their own, given by path as a user gives theirs."""
    import glob
    import os
    import rospkg
    files = sorted(glob.glob(os.path.join(rospkg.RosPack().get_path("pomdp_rl"), "robots", "*", "*.yaml")))
    return {os.path.splitext(os.path.basename(f))[0]: f for f in files}


def outputs_of_launched_stages(prefix):
    """The last parts of the output topics under `prefix` that the launch file gave its stage
    nodes (e.g. "rv" of /test/rv): the stages this test's graph holds, as its launch file says."""
    names = []
    for key in rospy.get_param_names():
        if key.endswith("/output_topic"):
            topic = rospy.get_param(key)
            if topic.startswith(prefix):
                names.append(topic[len(prefix):])
    return sorted(names)


class Nodes:
    """Nodes a test starts itself (roslaunch's script API), each with its private parameters;
    stopped with the test."""

    def __init__(self):
        self.launch = roslaunch.scriptapi.ROSLaunch()
        self.launch.start()
        self.processes = []

    def start(self, package, node_type, name, namespace="/", args="", params=None, remaps=()):
        for key, value in (params or {}).items():
            rospy.set_param(f"{namespace.rstrip('/')}/{name}/{key}", value)
        node = roslaunch.core.Node(package, node_type, name=name, namespace=namespace, args=args,
                                   remap_args=list(remaps), output="log")
        self.processes.append(self.launch.launch(node))

    def nodelet(self, plugin, name, namespace, manager, params=None, remaps=()):
        self.start("nodelet", "nodelet", name, namespace, f"load {plugin} {manager}", params, remaps)

    def stop(self):
        self.launch.stop()
