"""The package's launch files seen from the wrappers that run them (experiment, replay): the
ARG:=VALUE arguments of a command line, and the arguments a launch file takes, so that a name it
does not have is refused instead of silently ignored by roslaunch."""

import os
import xml.etree.ElementTree as ElementTree


def launch_arguments(argv):
    """{name: value} of ARG:=VALUE arguments; ValueError for anything else."""
    arguments = {}
    for a in argv:
        if ":=" not in a:
            raise ValueError(f"expected ARG:=VALUE, got '{a}'")
        name, value = a.split(":=", 1)
        arguments[name] = value
    return arguments


def launch_path(name):
    """The package's launch/NAME."""
    try:
        import rospkg
        return os.path.join(rospkg.RosPack().get_path("pomdp_rl"), "launch", name)
    except Exception:  # not on a ROS package path: the source tree this module is in
        return os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "..", "launch", name)


def known_arguments(name):
    """The arguments launch/NAME takes from the command line: its top-level <arg>s that have no
    fixed value (a value makes the argument the file's own)."""
    root = ElementTree.parse(launch_path(name)).getroot()
    return [arg.get("name") for arg in root.findall("arg") if arg.get("value") is None]


def boolean_arguments(name):
    """The arguments of launch/NAME whose default is true or false: roslaunch reads any other
    value of theirs as it likes (lockstep:=flase ran a lockstep run), so the wrappers refuse it."""
    root = ElementTree.parse(launch_path(name)).getroot()
    return [arg.get("name") for arg in root.findall("arg")
            if arg.get("value") is None and arg.get("default") in ("true", "false")]


def check_arguments(arguments, name, own=()):
    """ValueError naming the arguments launch/NAME does not have (roslaunch would ignore them);
    ROS's own special arguments (__name, __ns, ...) pass. `own`: the ones the wrapper sets itself,
    not the user's to give. A boolean argument given another value than true or false is refused too."""
    known = [a for a in known_arguments(name) if a not in own]
    unknown = [a for a in arguments if a not in known and not a.startswith("__")]
    if unknown:
        raise ValueError(f"unknown argument{'s' if len(unknown) > 1 else ''} "
                         f"{', '.join(repr(u) for u in unknown)} (known: {', '.join(known)})")
    for argument in boolean_arguments(name):
        if argument in arguments and arguments[argument] not in ("true", "false"):
            raise ValueError(f"{argument}: {arguments[argument]!r}; allowed: true, false")
