"""A single-node Slurm cluster on this machine for the tests: its own munged (own key and socket),
slurmctld and slurmd with a slurm.conf of its own, every file under one temporary folder, ports
picked free. Needs root (SlurmUser=root) and the packages slurm-wlm and munge."""

import os
import shutil
import socket
import subprocess
import tempfile
import time
from pathlib import Path

DAEMONS = ("munged", "slurmctld", "slurmd")


def missing_programs():
    return [p for p in DAEMONS + ("sbatch", "squeue", "sinfo", "scontrol") if shutil.which(p) is None
            and not Path("/usr/sbin", p).exists()]


def _program(name):
    return shutil.which(name) or str(Path("/usr/sbin") / name)


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class LocalSlurm:
    """with LocalSlurm() as cluster: ... env=cluster.env ...; the daemons stop on exit, also on failure."""

    def __init__(self):
        self.folder = Path(tempfile.mkdtemp(prefix="pomdp_rl_slurm_"))
        self.processes, self.logs_open = [], []
        self.host = socket.gethostname()
        self.env = dict(os.environ, SLURM_CONF=str(self.folder / "slurm.conf"))

    def __enter__(self):
        try:
            self._start()
        except BaseException:
            self.stop()
            raise
        return self

    def __exit__(self, *exc):
        self.stop()

    def _start(self):
        f = self.folder
        (f / "state").mkdir()
        (f / "spool").mkdir()
        (f / "munge.key").write_bytes(os.urandom(1024))
        (f / "munge.key").chmod(0o600)
        ctld_port, slurmd_port = _free_port(), _free_port()
        # CPUs=2 whatever the machine has: config_overrides keeps a smaller one from being drained.
        (f / "slurm.conf").write_text(f"""\
ClusterName=pomdprltest
SlurmctldHost={self.host}(127.0.0.1)
SlurmctldPort={ctld_port}
SlurmdPort={slurmd_port}
AuthType=auth/munge
AuthInfo=socket={f}/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation={f}/state
SlurmdSpoolDir={f}/spool
SlurmctldPidFile={f}/slurmctld.pid
SlurmdPidFile={f}/slurmd.pid
SlurmctldLogFile={f}/slurmctld.log
SlurmdLogFile={f}/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SchedulerParameters=sched_interval=1
SlurmdParameters=config_overrides
NodeName={self.host} NodeAddr=127.0.0.1 CPUs=2 RealMemory=1000 State=UNKNOWN
PartitionName=test Nodes={self.host} Default=YES MaxTime=INFINITE State=UP
""")
        self._launch([_program("munged"), "--force", "--foreground", f"--socket={f}/munge.socket",
                      f"--key-file={f}/munge.key", f"--pid-file={f}/munged.pid", f"--log-file={f}/munged.log",
                      f"--seed-file={f}/munged.seed"], "munged")
        self._wait_for(lambda: (f / "munge.socket").exists(), "munged to open its socket")
        self._launch([_program("slurmctld"), "-D", "-i"], "slurmctld")
        self._wait_for(lambda: self._ok(["scontrol", "ping"]) and "UP" in self._out(["scontrol", "ping"]),
                       "slurmctld to answer")
        self._launch([_program("slurmd"), "-D", "-N", self.host], "slurmd")
        self._wait_for(lambda: "idle" in self._out(["sinfo", "-h", "-o", "%T"]), "the node to be idle")

    def _launch(self, command, name):
        log = open(self.folder / f"{name}.out", "w")
        self.logs_open.append(log)
        self.processes.append(subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, env=self.env))

    def _ok(self, command):
        return subprocess.run(command, env=self.env, capture_output=True).returncode == 0

    def _out(self, command):
        return subprocess.run(command, env=self.env, capture_output=True, text=True).stdout

    def _wait_for(self, condition, what, timeout=30.0):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if any(p.poll() is not None for p in self.processes):
                break
            if condition():
                return
            time.sleep(0.3)
        raise RuntimeError(f"timed out waiting for {what}; logs:\n{self.logs()}")

    def logs(self):
        text = []
        for path in sorted(self.folder.glob("*.out")) + sorted(self.folder.glob("*.log")):
            text.append(f"--- {path.name}\n{path.read_text(errors='replace')[-3000:]}")
        return "\n".join(text)

    def stop(self):
        """Cancels every job (their steps outlive slurmd otherwise), then stops the daemons."""
        if any(p.poll() is None for p in self.processes):
            subprocess.run(["scancel", "-u", "root"], env=self.env,
                           capture_output=True)
            deadline = time.monotonic() + 10
            while time.monotonic() < deadline and self._out(["squeue", "-h"]).strip():
                time.sleep(0.3)
        for process in reversed(self.processes):
            if process.poll() is None:
                process.terminate()
                try:
                    process.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    process.kill()
                    process.wait()
        self.processes = []
        for log in self.logs_open:
            log.close()
        shutil.rmtree(self.folder, ignore_errors=True)
