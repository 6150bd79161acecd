"""What the wrappers (experiment, replay) do around roslaunch: /use_sim_time put back as it was on
a roscore that outlives the launch, and roslaunch's red "REQUIRED process has died" banner told
apart from a failure (a required process that finished cleanly is how a graph ends normally)."""

import re

ESCAPE = re.compile(r"\x1b\[[0-9;]*m")


class SimTime:
    """/use_sim_time on a running roscore: read before a launch, put back after it."""

    def __init__(self, caller):
        import rosgraph
        self.master = rosgraph.Master(caller)
        self.online = self.master.is_online()
        self.had = self.online and self.master.hasParam("/use_sim_time")
        self.value = self.master.getParam("/use_sim_time") if self.had else None

    def restore(self):
        if not self.online or not self.master.is_online():
            return  # roslaunch started its own roscore, gone with it
        if self.had:
            self.master.setParam("/use_sim_time", self.value)
        elif self.master.hasParam("/use_sim_time"):
            self.master.deleteParam("/use_sim_time")


class RequiredBanner:
    """Reads roslaunch's output line by line and holds back the banner of a required process,
    from "REQUIRED process [NAME-N] has died!" to its closing line of "=". feed(line) returns what
    to show: the line itself outside a banner, nothing inside one, and at its end `cleanly(name)`
    when the process finished cleanly, else the banner as roslaunch wrote it."""

    START = re.compile(r"REQUIRED process \[([^\]]+?)(-\d+)?\] has died!")

    def __init__(self, cleanly):
        self.cleanly, self.lines, self.name = cleanly, [], None
        self.ended_cleanly = []  # the names of the required processes that finished cleanly

    def feed(self, line):
        start = self.START.search(line)
        if start and not self.lines:
            self.lines, self.name = [line], start.group(1)
            return ""
        if not self.lines:
            return line
        self.lines.append(line)
        if not ESCAPE.sub("", line).startswith("=" * 20):
            return ""
        banner, self.lines = self.lines, []
        if any("process has finished cleanly" in b for b in banner):
            self.ended_cleanly.append(self.name)
            return self.cleanly(self.name)
        return "".join(banner)
