"""A command a ROS test runs, bounded in time: in a session of its own, its output in files.

subprocess.run(..., timeout=T) kills only the process it started and then reads its pipes to
their end; the nodes of a roslaunch it killed hold those pipes open (roslaunch starts each node in
a session of its own), so a run that hangs held its rostest to the test's time limit with nothing
said. Here the output goes to files, and at its timeout the command's session is interrupted as
Ctrl-C would (roslaunch then stops its nodes), killed if it does not end, and the test fails
naming the command with what it printed."""
import os
import signal
import subprocess
import tempfile

STOP_GRACE_S = 20  # roslaunch's own shutdown: SIGINT to each node, SIGTERM and SIGKILL after


class Timeout(AssertionError):
    """A bounded command that did not end in time: a test failure, with its output."""


def run(command, timeout, check=False):
    """The command's CompletedProcess (text stdout and stderr); a Timeout after `timeout` s."""
    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        process = subprocess.Popen(command, stdout=out, stderr=err, text=True, start_new_session=True)
        try:
            process.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            stop(process)
            raise Timeout("%s: still running after %s s; its output ends:\n%s\n%s"
                          % (" ".join(command), timeout, read(out)[-3000:], read(err)[-3000:]))
        result = subprocess.CompletedProcess(command, process.returncode, read(out), read(err))
    if check:
        result.check_returncode()
    return result


class Background:
    """A command left running while the test acts on it (`with Background(command) as run:`), its
    stdout and stderr together in a file; stopped as run() stops it if the test leaves it running."""

    def __init__(self, command):
        self.command = command
        self.out = tempfile.TemporaryFile("w+")
        self.process = subprocess.Popen(command, stdout=self.out, stderr=subprocess.STDOUT, text=True,
                                        start_new_session=True)

    def poll(self):
        return self.process.poll()

    def finish(self, timeout):
        """(exit code, output) once it ends; a Timeout after `timeout` s."""
        try:
            self.process.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            stop(self.process)
            raise Timeout("%s: still running after %s s; its output ends:\n%s"
                          % (" ".join(self.command), timeout, read(self.out)[-3000:]))
        return self.process.returncode, read(self.out)

    def __enter__(self):
        return self

    def __exit__(self, *_):
        if self.process.poll() is None:
            stop(self.process)
        self.out.close()


def stop(process):
    """Interrupt the process's session, then kill it if it is still there after STOP_GRACE_S."""
    for sig, grace in ((signal.SIGINT, STOP_GRACE_S), (signal.SIGKILL, STOP_GRACE_S)):
        try:
            os.killpg(process.pid, sig)
        except ProcessLookupError:
            return
        try:
            process.wait(timeout=grace)
            return
        except subprocess.TimeoutExpired:
            continue


def read(file):
    file.seek(0)
    return file.read()
