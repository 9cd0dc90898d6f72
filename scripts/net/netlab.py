"""Two hosts on one machine: two network namespaces, "sim" (10.200.0.1) and "est" (10.200.0.2),
joined either by a veth pair or through link_emulator (TUN devices: delay, jitter, loss, an
outage on demand). Both ends are called lwveth0 inside their namespace, so one Cyclone config
serves both sides. Addresses exist only inside the namespaces; the host's interfaces are never
touched. Needs root.

    with NetLab("t1", emulator=path, delay_ms=5, jitter_ms=1, loss=0.1) as lab:
        lab.popen("sim", [...]); lab.outage()   # SIGUSR1 to the emulator
"""
import os
import re
import signal
import subprocess
import time

SIM_ADDR = "10.200.0.1"
EST_ADDR = "10.200.0.2"
IFNAME = "lwveth0"


def _ip(*args, check=True):
    return subprocess.run(["ip", *args], capture_output=True, text=True, check=check)


def why_not_available():
    """None if namespaces can be made here, else the reason."""
    if os.geteuid() != 0:
        return f"network namespaces need root (uid {os.geteuid()})"
    try:
        _ip("netns", "list")
    except (OSError, subprocess.CalledProcessError) as e:
        return f"'ip netns' is not available ({e})"
    probe = f"lw_probe_{os.getpid()}"
    if _ip("netns", "add", probe, check=False).returncode != 0:
        return "'ip netns add' is not allowed here"
    _ip("netns", "del", probe, check=False)
    return None


def cyclone_xml(base_xml, out_path, extra_internal=""):
    """The shipped container config (docker/cyclonedds.xml) with its peers replaced by the two
    namespace addresses, lwveth0 as the interface and `extra_internal` (XML) added to
    <Internal> (e.g. <Test><XmitLossiness>100</XmitLossiness></Test>)."""
    with open(base_xml) as f:
        xml = f.read()
    xml = xml.replace('<Peer address="sim-server"/>', f'<Peer address="{SIM_ADDR}"/>')
    xml = xml.replace('<Peer address="estimator"/>', f'<Peer address="{EST_ADDR}"/>')
    if SIM_ADDR not in xml or EST_ADDR not in xml:
        raise RuntimeError(f"{base_xml}: no sim-server / estimator peers to replace")
    xml = xml.replace("<General>", f'<General><Interfaces><NetworkInterface name="{IFNAME}"/>'
                      "</Interfaces>", 1)
    if extra_internal:
        if "<Internal>" in xml:
            xml = xml.replace("<Internal>", "<Internal>" + extra_internal, 1)
        else:
            xml = xml.replace("</Domain>", f"<Internal>{extra_internal}</Internal></Domain>", 1)
    with open(out_path, "w") as f:
        f.write(xml)
    return out_path


class NetLab:
    """Context manager: creates the namespaces and the link, deletes them on exit (always)."""

    def __init__(self, tag, emulator=None, delay_ms=0.0, jitter_ms=0.0, loss=0.0, outage_s=2.0,
                 log_dir="/tmp", rt_priority=0, rt_children=True):
        self.tag = re.sub(r"[^a-z0-9]", "", tag.lower())[:8]
        self.ns = {"sim": f"lw_{self.tag}_sim", "est": f"lw_{self.tag}_est"}
        self.emulator = emulator
        self.emu_args = ["--delay-ms", str(delay_ms), "--jitter-ms", str(jitter_ms), "--loss",
                         str(loss), "--outage", str(outage_s)]
        self.emu = None
        # SCHED_FIFO priority for the emulator and (rt_children) the processes started here
        # (0: none): the emulated link and a robot's processes are not starved by unrelated load.
        self.chrt = ["chrt", "-f", str(rt_priority)] if rt_priority > 0 else []
        self.child_chrt = self.chrt if rt_children else []
        self.emu_log = os.path.join(log_dir, f"link_emulator_{self.tag}.log")
        self.children = []

    def __enter__(self):
        try:
            self._up()
        except Exception:
            self.close()
            raise
        return self

    def __exit__(self, *exc):
        self.close()

    def _up(self):
        for ns in self.ns.values():
            _ip("netns", "del", ns, check=False)  # a leftover of an interrupted run
            _ip("netns", "add", ns)
        if self.emulator:
            ta, tb = f"lw{self.tag}a", f"lw{self.tag}b"
            self.emu = subprocess.Popen([*self.chrt, self.emulator, "--tun-a", ta, "--tun-b", tb,
                                         *self.emu_args], stdout=open(self.emu_log, "w"),
                                        stderr=subprocess.STDOUT)
            for _ in range(200):
                if (_ip("link", "show", ta, check=False).returncode == 0 and
                        _ip("link", "show", tb, check=False).returncode == 0):
                    break
                if self.emu.poll() is not None:
                    raise RuntimeError(f"link_emulator exited: {open(self.emu_log).read()}")
                time.sleep(0.05)
            _ip("link", "set", ta, "netns", self.ns["sim"])
            _ip("link", "set", tb, "netns", self.ns["est"])
            _ip("-n", self.ns["sim"], "link", "set", ta, "name", IFNAME)
            _ip("-n", self.ns["est"], "link", "set", tb, "name", IFNAME)
        else:
            _ip("link", "add", IFNAME, "netns", self.ns["sim"], "type", "veth", "peer", "name",
                IFNAME, "netns", self.ns["est"])
        for side, addr in (("sim", SIM_ADDR), ("est", EST_ADDR)):
            ns = self.ns[side]
            _ip("-n", ns, "addr", "add", f"{addr}/24", "dev", IFNAME)
            _ip("-n", ns, "link", "set", "lo", "up")
            _ip("-n", ns, "link", "set", IFNAME, "up")

    def popen(self, side, argv, log_path, env=None):
        """Starts argv inside the namespace of `side` ("sim" or "est"); output to log_path."""
        p = subprocess.Popen(["ip", "netns", "exec", self.ns[side], *self.child_chrt, *argv],
                             stdout=open(log_path, "w"), stderr=subprocess.STDOUT, env=env)
        self.children.append(p)
        return p

    def outage(self):
        """Takes the emulated link down for its configured outage length."""
        if self.emu is None:
            raise RuntimeError("outage() needs the emulated link")
        self.emu.send_signal(signal.SIGUSR1)

    def close(self):
        for p in self.children:
            if p.poll() is None:
                p.kill()
                p.wait()
        if self.emu is not None and self.emu.poll() is None:
            self.emu.send_signal(signal.SIGTERM)
            try:
                self.emu.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.emu.kill()
        for ns in self.ns.values():
            _ip("netns", "del", ns, check=False)
