"""Test hosts on one machine: Linux network namespaces on a bridge, with Open MPI across them.

``TestHosts(["h1", "h2", "client"])`` makes, for every name, a network namespace with a veth link to
a bridge in the root namespace and an address of its own in a private /24 (the bridge holds .1).
Processes started in a host see its name as their hostname (a UTS namespace of their own) and only
its network: loopback and the test link. ``mpiexec`` runs in the root namespace and starts its
daemons through an rsh agent that enters the host's namespace instead of ssh; the daemons and the
ranks talk TCP over the test links only (``btl tcp,self``, ``oob/btl_tcp_if_include``), with TCP
keepalives so that a host whose link goes down is noticed within seconds.

Everything is removed when the ``with`` block ends, also on an exception, SIGINT or SIGTERM; leftovers
of test processes that died without cleaning up (SIGKILL) are removed when the next one starts.
Needs root (or CAP_NET_ADMIN and CAP_SYS_ADMIN); ``available()`` says why not otherwise.
"""

import itertools
import os
import re
import signal
import subprocess
import tempfile

PREFIX = "sgvis"
_NAME = re.compile(rf"^{PREFIX}(\d+)-")
_LINK = re.compile(r"^sg(?:br|v)(\d+)")
_instances = itertools.count()


def _ip(*args, check=True):
    return subprocess.run(["ip", *args], capture_output=True, text=True, check=check)


def _alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        pass
    return True


def _kill_everything_in(namespace):
    for pid in _ip("netns", "pids", namespace, check=False).stdout.split():
        try:
            os.kill(int(pid), signal.SIGKILL)
        except ProcessLookupError:
            pass


def available():
    """None when network namespaces can be made here, else the reason they cannot."""
    if os.geteuid() != 0:
        return "network namespaces need root (CAP_NET_ADMIN, CAP_SYS_ADMIN); this process is not root"
    probe = f"{PREFIX}{os.getpid()}-probe"
    made = _ip("netns", "add", probe, check=False)
    if made.returncode != 0:
        return f"'ip netns add' failed: {made.stderr.strip()}"
    _ip("netns", "delete", probe, check=False)
    return None


def remove_stale():
    """Deletes the namespaces (and what runs in them) and links of test processes that no longer
    exist."""
    for line in _ip("netns", "list").stdout.splitlines():
        name = line.split()[0] if line.split() else ""
        match = _NAME.match(name)
        if match and not _alive(int(match.group(1))):
            _kill_everything_in(name)
            _ip("netns", "delete", name, check=False)
    for line in _ip("-o", "link", "show").stdout.splitlines():
        name = line.split(":")[1].strip().split("@")[0]
        match = _LINK.match(name)
        if match and not _alive(int(match.group(1))):
            _ip("link", "delete", name, check=False)


class TestHosts:
    """Hosts named `names` on a private network; see the module's docstring."""

    __test__ = False  # not a pytest test class

    def __init__(self, names):
        self.names = list(names)
        # Names carry the process id (for remove_stale) and an instance number: a deleted
        # namespace's links may outlive it for a moment.
        self.pid, instance = os.getpid(), next(_instances) % 100
        self.subnet = f"10.213.{20 + (self.pid + instance) % 200}"
        self.bridge = f"sgbr{self.pid}i{instance}"
        self.namespaces = {name: f"{PREFIX}{self.pid}-{instance}-{name}" for name in self.names}
        self.addresses = {name: f"{self.subnet}.{k + 2}" for k, name in enumerate(self.names)}
        self.links = {name: f"sgv{self.pid}i{instance}x{k}" for k, name in enumerate(self.names)}
        self.folder = None
        self._previous_handlers = {}

    # -- lifetime --------------------------------------------------------------------------------
    def __enter__(self):
        remove_stale()
        for signum in (signal.SIGINT, signal.SIGTERM):
            self._previous_handlers[signum] = signal.signal(signum, self._interrupted)
        try:
            self._create()
        except BaseException:
            self.close()
            raise
        return self

    def __exit__(self, *exc):
        self.close()

    def _interrupted(self, signum, frame):
        self.close()
        raise KeyboardInterrupt(f"signal {signum}: test hosts removed")

    def _create(self):
        self.folder = tempfile.mkdtemp(prefix="sgvis-hosts-")
        _ip("link", "add", self.bridge, "type", "bridge")
        _ip("addr", "add", f"{self.subnet}.1/24", "dev", self.bridge)
        _ip("link", "set", self.bridge, "up")
        for name in self.names:
            ns, link = self.namespaces[name], self.links[name]
            _ip("netns", "add", ns)
            _ip("link", "add", link, "type", "veth", "peer", "name", "eth0", "netns", ns)
            _ip("link", "set", link, "master", self.bridge, "up")
            _ip("-n", ns, "addr", "add", f"{self.addresses[name]}/24", "dev", "eth0")
            _ip("-n", ns, "link", "set", "eth0", "up")
            _ip("-n", ns, "link", "set", "lo", "up")
        self.agent = os.path.join(self.folder, "netns-agent")
        with open(self.agent, "w") as f:
            f.write(self._agent_script())
        os.chmod(self.agent, 0o755)

    def close(self):
        """Kills what still runs on the hosts, removes the links, namespaces, bridge and agent."""
        for name, ns in self.namespaces.items():
            _kill_everything_in(ns)
            _ip("link", "delete", self.links[name], check=False)
            _ip("netns", "delete", ns, check=False)
        _ip("link", "delete", self.bridge, check=False)
        if self.folder and os.path.isdir(self.folder):
            subprocess.run(["rm", "-rf", self.folder], check=False)
        for signum, handler in self._previous_handlers.items():
            signal.signal(signum, handler)
        self._previous_handlers = {}

    # -- running things --------------------------------------------------------------------------
    def command(self, name, argv):
        """`argv` run in host `name`, with the host's name as hostname."""
        return [
            "ip",
            "netns",
            "exec",
            self.namespaces[name],
            "unshare",
            "--uts",
            "sh",
            "-c",
            'hostname "$0" && exec "$@"',
            name,
            *argv,
        ]

    def _agent_script(self):
        # Open MPI calls "AGENT HOST COMMAND..." as it would call ssh: COMMAND is shell text.
        cases = "\n".join(f"  {self.addresses[n]}) ns={self.namespaces[n]}; name={n} ;;" for n in self.names)
        return f"""#!/bin/sh
# Open MPI's rsh agent for the test hosts: enters the host's network namespace instead of ssh.
host="$1"; shift
case "$host" in
{cases}
  *) echo "netns-agent: unknown test host $host" >&2; exit 1 ;;
esac
exec ip netns exec "$ns" unshare --uts sh -c 'hostname "$0" && exec sh -c "$1"' "$name" "$*"
"""

    def mpi_env(self, env):
        """`env` with the Open MPI settings that launch across the test hosts over their links."""
        network = f"{self.subnet}.0/24"
        return dict(
            env,
            OMPI_MCA_plm_rsh_agent=self.agent,
            OMPI_MCA_plm_rsh_no_tree_spawn="1",
            OMPI_MCA_pml="ob1",
            OMPI_MCA_btl="tcp,self",
            OMPI_MCA_btl_tcp_if_include=network,
            OMPI_MCA_oob_tcp_if_include=network,
            OMPI_MCA_oob_tcp_keepalive_time="2",
            OMPI_MCA_oob_tcp_keepalive_intvl="1",
            OMPI_MCA_oob_tcp_keepalive_probes="3",
            OMPI_ALLOW_RUN_AS_ROOT="1",
            OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
            OMPI_MCA_rmaps_base_oversubscribe="1",
        )

    def mpiexec(self, slots, argv):
        """mpiexec over `slots` ({host name: ranks}, in rank order) running `argv`, as on a real
        cluster: a hostfile, and the environment the ranks need passed with -x."""
        hostfile = os.path.join(self.folder, f"hosts-{next(_instances)}")
        with open(hostfile, "w") as f:
            f.writelines(f"{self.addresses[name]} slots={count}\n" for name, count in slots.items())
        return [
            "mpiexec",
            "--hostfile",
            hostfile,
            "-n",
            str(sum(slots.values())),
            "--map-by",
            "slot",
            *[a for v in ("DISPLAY", "PV_PLUGIN_PATH", "PYTHONPATH") if v in os.environ for a in ("-x", v)],
            *argv,
        ]

    def link_down(self, name):
        """Cuts host `name` off the network (its link goes down; nothing is told)."""
        _ip("link", "set", self.links[name], "down")

    def describe(self):
        return ", ".join(f"{name}={self.addresses[name]} ({self.namespaces[name]})" for name in self.names)
