#!/usr/bin/env python3
"""The soak: the simulated deployment under a seeded schedule of faults, its invariants checked.

uwb_launch runs uwb_sim (4 TIERS anchors on drifting robots, 6 PANS tags), one uwb_bridge per
anchor, one for the tags, uwb_calibrator (a round every 4 s, a state file) and 3 localizer shards,
on loopback. The soak watches the wire through `uwb_ctl echo` (ranges, tags, anchors, status) and
/proc, and follows a schedule drawn from --seed:
  - kill -9 of each participant in turn (uwb_launch restarts it);
  - a device vanishing and coming back (uwb_sim --control), bursts of garbage and truncated lines;
  - operator requests (`uwb_ctl calibrate`) at random instants, some right after a round's SOLVING
    status, some interrupted (Ctrl-C: ABORT).
With --hosts netns (the default where network namespaces can be made: root, iproute2), each
participant runs on a host of its own, a network namespace without multicast on one bridge, with a
Fast DDS Discovery Server on another (h1 devices: uwb_sim and the bridges; h2 the calibrator; h3-h5
the shards; h6 the Discovery Server; h7 the soak's own uwb_ctl), and the schedule also cuts one
host off for 5 s (link down) in turn. Otherwise everything runs on loopback, without partitions.
A clock step needs a host with a clock of its own (time namespaces do not move the wall clock):
not done (the report says so).

Invariants, in build/soak/report.json (docs/reliability.md has the fields):
  - every operator request ends DONE or FAILED (or is aborted by the operator) within its timeout;
  - calibration_id never goes back on the wire, nor in the state file; the state file is always
    whole and readable, also right after a kill of the calibrator;
  - every tag update (a tag's ranges to >= 3 anchors on /uwb/ranges) is fixed exactly once outside
    the fault windows (each listed with its cause, start and length);
  - RSS and open descriptors per process: the slope, after the first 5 minutes (the first fifth
    of shorter runs);
  - no process exits that the schedule did not kill.
Exit 0 when every invariant holds (the slopes are reported, not judged), 1 otherwise, 2 on a
set-up error.
"""

import argparse
import json
import os
import random
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time

TAGS = [0x1A01, 0x1A02, 0x1A03, 0x1A04, 0x1A05, 0x1A06]
SHARDS = 3
PERIOD_S = 4
ROUND_TIMEOUT_S = 6
REQUEST_TIMEOUT_S = 30
PARTITION_S = 5.0
PARTITIONED = ["shard1", "calibrator", "devices", "shard0", "shard2"]
PARTICIPANTS = (["calibrator"] + [f"localizer_shard{k}" for k in range(SHARDS)] +
                [f"bridge_anchor{i}" for i in range(1, 5)] + ["bridge_tags"])


def deployment(domain, run, hosts=None, bindir=None):
    """The deployment file; with `hosts` (role -> network namespace) each process runs in its host's
    namespace (`ip netns exec`, the program's own pid: uwb_launch kills and restarts it as usual)."""
    restart = ", wait_for_ports: true, max_restarts: 100000, max_backoff_s: 0.5"

    def proc(name, exe, args, host, extra):
        if not hosts:
            a = f", args: [{', '.join(args)}]" if args else ""
            return f"    - {{name: {name}, executable: {exe}{a}{extra}}}"
        argv = ["netns", "exec", hosts[host], os.path.join(bindir, exe), "--config", f"{run}/deploy.yaml"] + args
        return (f"    - {{name: {name}, executable: {IP}, args: [{', '.join(argv)}], pass_config: false{extra}}}")
    y = [f"domain_id: {domain}", "network: soak", "anchors:"]
    y += [f"  - {{id: {i}, height: 0.3}}" for i in range(1, 5)]
    y += [f"calibrator: {{dimensions: 2, measurements_per_pair: 5, period_s: {PERIOD_S}, "
          f"round_timeout_s: {ROUND_TIMEOUT_S}, state_file: {run}/state/anchors.yaml}}",
          f"localizer: {{dimensions: 2, tag_height: 1.0, shards: {SHARDS}}}", "tf: {tags: false}", "devices:"]
    y += [f"  - {{port: {run}/anchor{i}, protocol: tiers-autocal, role: anchor, id: {i}, range_offset: -0.3574}}"
          for i in range(1, 5)]
    for n, t in enumerate(TAGS, 1):
        protocol = "pans-tlv" if n % 3 == 0 else "pans-shell"
        y.append(f"  - {{port: {run}/tag{n}, protocol: {protocol}, role: tag, id: 0x{t:04X}}}")
    y += ["sim:", "  seed: 7", "  step_s: 0.5", "  steps: 0",
          "  area: {min: [-5.0, -5.0, 0.0], max: [20.0, 12.0, 2.0]}", "  anchors:"]
    for i, (x, yy, vx, vy) in enumerate([(0, 0, .02, .01), (8, 0, .03, -.01), (8, 6, .02, .01), (0, 6, .02, 0)], 1):
        y.append(f"    - {{id: {i}, position: [{x}.0, {yy}.0, 0.3], motion: {{model: paper, velocity: [{vx}, {vy}, 0.0], "
                 "noise: 0.02, max_step: 0.1}}")
    y.append("  tags:")
    for t, (x, yy) in zip(TAGS, [(2.5, 2.0), (5.5, 4.0), (4.0, 3.0), (3.0, 4.5), (6.0, 1.5), (2.0, 3.5)]):
        y.append(f"    - {{id: 0x{t:04X}, position: [{x}, {yy}, 1.0], motion: {{model: in_hull, noise: 0.01}}}}")
    y += ["  ranging:", "    anchors: {sigma: 0.035, sigma_per_m: 0.001, offset: 0.3574, quantum: 0.01}",
          "    tags: {sigma: 0.04, sigma_per_m: 0.001, quantum: 0.001}",
          "  pans: {max_anchors: 4, anchor_positions: initial}",
          "launch:", "  grace_s: 3", "  processes:",
          proc("sim", "uwb_sim", ["--control", f"{run}/sim_control"], "devices", ", restart: never, ends_launch: true")]
    for i in range(1, 5):
        y.append(proc(f"bridge_anchor{i}", "uwb_bridge", ["--device", f"{run}/anchor{i}"], "devices", restart))
    devices = [x for n in range(1, len(TAGS) + 1) for x in ("--device", f"{run}/tag{n}")]
    y.append(proc("bridge_tags", "uwb_bridge", devices, "devices", restart))
    y.append(proc("calibrator", "uwb_calibrator", [], "calibrator", restart))
    for k in range(SHARDS):
        y.append(proc(f"localizer_shard{k}", "uwb_localizer", ["--shard", f"'{k}'"], f"shard{k}", restart))
    return "\n".join(y) + "\n"


IP = "/usr/sbin/ip" if os.path.exists("/usr/sbin/ip") else "/sbin/ip"
HOSTS = ["devices", "calibrator"] + [f"shard{k}" for k in range(SHARDS)] + ["discovery", "soak"]


def sh(*argv):
    subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)


class Hosts:
    """Network namespaces <tag>h1..h7 on a bridge in <tag>br, 10.78.0.<i>/24, multicast off: only
    unicast reaches another host, so participants find each other through the Discovery Server."""

    def __init__(self):
        self.tag = f"uwbsoak{os.getpid()}"
        self.made = []
        self.ns = {role: f"{self.tag}h{i}" for i, role in enumerate(HOSTS, 1)}

    def ip_of(self, role):
        return f"10.78.0.{HOSTS.index(role) + 1}"

    def make(self):
        br = f"{self.tag}br"
        sh(IP, "netns", "add", br)
        self.made.append(br)
        sh(IP, "-n", br, "link", "add", "br0", "type", "bridge")
        sh(IP, "-n", br, "link", "set", "br0", "up")
        for i, role in enumerate(HOSTS, 1):
            ns = self.ns[role]
            sh(IP, "netns", "add", ns)
            self.made.append(ns)
            sh(IP, "-n", ns, "link", "set", "lo", "up")
            sh(IP, "-n", br, "link", "add", f"v{i}", "type", "veth", "peer", "name", "eth0", "netns", ns)
            sh(IP, "-n", br, "link", "set", f"v{i}", "master", "br0")
            sh(IP, "-n", br, "link", "set", f"v{i}", "up")
            sh(IP, "-n", ns, "addr", "add", f"10.78.0.{i}/24", "dev", "eth0")
            sh(IP, "-n", ns, "link", "set", "eth0", "multicast", "off")
            sh(IP, "-n", ns, "link", "set", "eth0", "up")

    def link(self, role, up):
        sh(IP, "-n", self.ns[role], "link", "set", "eth0", "up" if up else "down")

    def remove(self):
        for ns in self.made:
            pids = subprocess.run([IP, "netns", "pids", ns], capture_output=True, text=True).stdout.split()
            for p in pids:
                try:
                    os.kill(int(p), signal.SIGKILL)
                except (OSError, ValueError):
                    pass
        time.sleep(0.5)
        for ns in self.made:
            subprocess.run([IP, "netns", "delete", ns], capture_output=True)

    @staticmethod
    def possible():
        if os.geteuid() != 0 or not os.path.exists(IP) or not shutil_which("fastdds"):
            return False
        probe = f"uwbsoakprobe{os.getpid()}"
        ok = subprocess.run([IP, "netns", "add", probe], capture_output=True).returncode == 0
        if ok:
            ok = subprocess.run([IP, "-n", probe, "link", "add", "p0", "type", "veth", "peer", "name", "p1"],
                                capture_output=True).returncode == 0
            subprocess.run([IP, "netns", "delete", probe], capture_output=True)
        return ok


def shutil_which(name):
    import shutil
    return shutil.which(name)


class Lines(threading.Thread):
    """Reads a child's stdout line by line, handing (receive time, line) to `sink`."""

    def __init__(self, proc, sink):
        super().__init__(daemon=True)
        self.proc, self.sink = proc, sink

    def run(self):
        for raw in self.proc.stdout:
            self.sink(time.time(), raw.rstrip("\n"))


class Soak:
    def __init__(self, args):
        self.a = args
        self.rng = random.Random(args.seed)
        self.lock = threading.Lock()
        self.pids = {}            # name -> current pid
        self.started = []         # (time, name, pid)
        self.ended = []           # (time, name, pid, how)
        self.killed = set()       # pids the schedule killed
        self.due = {}             # (tag, stamp ms) -> number of anchor ranges
        self.fixes = {}           # (tag, stamp ms) -> fixes
        self.maps = []            # (received, calibration_id)
        self.statuses = []        # (received, request, state, message)
        self.solving = threading.Event()
        self.samples = {}         # (name, pid) -> [(t, rss MiB, fds)]
        self.faults = []          # {kind, target, at, ...}
        self.windows = []         # {cause, start, length}
        self.requests = []        # {start, end, outcome, request, detail, aborted}
        self.state_ids = []       # (time, calibration_id) read from the state file
        self.state_errors = []
        self.launch_log = []

    # ---- the observers ----------------------------------------------------------------------
    def on_launch(self, t, line):
        with self.lock:
            self.launch_log.append(f"{t:.3f} {line}")
            m = re.search(r"\b(?:re)?started (\S+) \(pid (\d+)", line)
            if m:
                self.pids[m.group(1)] = int(m.group(2))
                self.started.append((t, m.group(1), int(m.group(2))))
            m = re.search(r"^uwb_launch: (\S+) \(pid (\d+)\) ended: (.*?)(;|$)", line)
            if m:
                self.ended.append((t, m.group(1), int(m.group(2)), m.group(3)))

    def on_ranges(self, t, line):
        m = re.match(r"^(\d+\.\d+) ranges round (\d+) n \d+:(.*)$", line)
        if not m or m.group(2) != "0":
            return
        header = m.group(1)
        body, _, stamps = m.group(3).partition(" | stamps")
        own = dict(s.split("@") for s in stamps.split())
        counts = {}
        for tag in re.findall(r" ([0-9a-f]{4})->\d+ ", body + " "):
            counts[tag] = counts.get(tag, 0) + 1
        with self.lock:
            for tag, n in counts.items():
                key = (int(tag, 16), own.get(tag, header))
                self.due[key] = max(self.due.get(key, 0), n)

    def on_tags(self, t, line):
        m = re.match(r"^(\d+\.\d+) tag ([0-9a-f]{4}) ", line)
        if m:
            key = (int(m.group(2), 16), m.group(1))
            with self.lock:
                self.fixes[key] = self.fixes.get(key, 0) + 1

    def on_anchors(self, t, line):
        m = re.match(r"^\d+\.\d+ map (\d+) ", line)
        if m:
            with self.lock:
                self.maps.append((t, int(m.group(1))))

    def on_status(self, t, line):
        m = re.match(r'^\d+\.\d+ status request (\d+) (\S+)(?: \S+)?(?: "(.*)")?$', line)
        if m:
            with self.lock:
                self.statuses.append((t, int(m.group(1)), m.group(2), m.group(3) or ""))
            if m.group(2) == "SOLVING":
                self.solving.set()

    def spawn(self, argv, sink=None, **kw):
        p = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=self.env,
                             start_new_session=True, **kw)
        if sink:
            Lines(p, sink).start()
        return p

    def ctl(self, *argv):
        cmd = [os.path.join(self.a.bin, "uwb_ctl"), "--config", self.cfg, *argv]
        return [IP, "netns", "exec", self.hosts.ns["soak"], *cmd] if self.hosts else cmd

    # ---- /proc ------------------------------------------------------------------------------
    def sample_proc(self):
        with self.lock:
            current = dict(self.pids)
        current["uwb_launch"] = self.launch.pid
        now = time.time()
        for name, pid in current.items():
            try:
                with open(f"/proc/{pid}/status") as f:
                    rss = next(int(l.split()[1]) for l in f if l.startswith("VmRSS:")) / 1024.0
                fds = len(os.listdir(f"/proc/{pid}/fd"))
            except (OSError, StopIteration):
                continue
            self.samples.setdefault((name, pid), []).append((now, rss, fds))

    def check_state_file(self):
        path = os.path.join(self.run, "state", "anchors.yaml")
        for broken in os.listdir(os.path.dirname(path)) if os.path.isdir(os.path.dirname(path)) else []:
            if broken.endswith(".broken") and broken not in {e.get("file") for e in self.state_errors}:
                self.state_errors.append({"at": time.time(), "file": broken, "error": "renamed .broken"})
        if not os.path.exists(path):
            return
        try:
            with open(path) as f:
                text = f.read()
            m = re.search(r"calibration_id:\s*(\d+)", text)
            if not m or not text.rstrip().endswith(("]", "}")) and "anchors" not in text:
                raise ValueError("no calibration_id / cut short")
            try:
                import yaml  # python3-yaml where present: the whole file must parse
                yaml.safe_load(text)
            except ImportError:
                pass
            cid = int(m.group(1))
            if self.state_ids and cid < self.state_ids[-1][1]:
                self.state_errors.append({"at": time.time(), "error": f"calibration_id {cid} after "
                                          f"{self.state_ids[-1][1]}"})
            self.state_ids.append((time.time(), cid))
        except Exception as e:  # a truncated or unreadable file
            self.state_errors.append({"at": time.time(), "error": f"{type(e).__name__}: {e}"})

    # ---- faults -----------------------------------------------------------------------------
    def window(self, cause, start, length):
        self.windows.append({"cause": cause, "start": round(start, 3), "length": round(length, 3)})

    def kill(self, name):
        with self.lock:
            pid = self.pids.get(name)
        if not pid:
            return
        t = time.time()
        self.killed.add(pid)
        os.kill(pid, signal.SIGKILL)
        restarted = None
        deadline = t + 20
        while time.time() < deadline:
            with self.lock:
                if self.pids.get(name) not in (None, pid):
                    restarted = next(s[0] for s in reversed(self.started) if s[1] == name)
                    break
            time.sleep(0.05)
        fault = {"kind": "kill -9", "target": name, "at": round(t, 3),
                 "restarted_after_s": round(restarted - t, 3) if restarted else None}
        self.faults.append(fault)
        back = restarted or t + 20
        if name.startswith("localizer_shard"):
            self.window(f"kill -9 {name} (takeover)", t, 1.0)
            self.window(f"{name} restarted (hand-back)", back, 3.0)
        elif name == "bridge_tags":
            self.window("kill -9 bridge_tags (tag devices reopened)", t, back - t + 8.0)
        if name == "calibrator":
            time.sleep(1.0)
            self.check_state_file()

    def device_fault(self):
        kind = self.rng.choice(["vanish", "garbage", "truncate", "vanish_anchor"])
        t = time.time()
        if kind == "vanish_anchor":
            port, amount, kind = f"anchor{self.rng.randint(1, 4)}", self.rng.choice([2, 3, 5]), "vanish"
        else:
            port = f"tag{self.rng.randint(1, len(TAGS))}"
            amount = {"vanish": self.rng.choice([2, 3, 5]), "garbage": self.rng.choice([64, 256, 1024]),
                      "truncate": self.rng.randint(1, 5)}[kind]
        try:
            fd = os.open(os.path.join(self.run, "sim_control"), os.O_WRONLY | os.O_NONBLOCK)
            os.write(fd, f"{kind} {port} {amount}\n".encode())
            os.close(fd)
        except OSError as e:
            self.faults.append({"kind": kind, "target": port, "at": round(t, 3), "error": str(e)})
            return
        self.faults.append({"kind": kind, "target": port, "at": round(t, 3), "amount": amount})
        if port.startswith("tag"):
            # A tag's updates while it is gone and until its bridge has reopened it and entered the
            # shell again; a burst garbles the lines of a second or so.
            self.window(f"{kind} {port}", t, amount + 8.0 if kind == "vanish" else 2.0)

    def partition(self, role):
        """Host `role` cut off (link down) for PARTITION_S."""
        t = time.time()
        self.hosts.link(role, False)
        time.sleep(PARTITION_S)
        self.hosts.link(role, True)
        self.faults.append({"kind": "partition", "target": role, "at": round(t, 3), "length_s": PARTITION_S})
        if role in ("devices",) or role.startswith("shard"):
            self.window(f"partition of host {role} ({PARTITION_S:g} s)", t, PARTITION_S + 1.0)

    def request(self, after_solving, abort_after):
        """One operator request: uwb_ctl calibrate, perhaps interrupted (ABORT)."""
        if after_solving:
            self.solving.clear()
            self.solving.wait(3 * PERIOD_S)
        t = time.time()
        p = self.spawn(self.ctl("calibrate", "--timeout", str(REQUEST_TIMEOUT_S)))
        r = {"start": round(t, 3), "after_solving": after_solving, "aborted": False}
        self.requests.append(r)

        def finish():
            try:
                out, _ = p.communicate(timeout=abort_after if abort_after else REQUEST_TIMEOUT_S + 20)
            except subprocess.TimeoutExpired:
                if abort_after:
                    r["aborted"] = True
                    p.send_signal(signal.SIGINT)
                try:
                    out, _ = p.communicate(timeout=REQUEST_TIMEOUT_S + 20)
                except subprocess.TimeoutExpired:
                    p.kill()
                    out, _ = p.communicate()
            r["end"] = round(time.time(), 3)
            r["exit"] = p.returncode
            m = re.search(r"START sent, request (\d+)", out)
            r["request"] = int(m.group(1)) if m else None
            if r["aborted"] and not m:
                r["outcome"] = "interrupted before its START"  # Ctrl-C while uwb_ctl was still discovering
            elif "ABORT sent" in out:
                r["outcome"] = "aborted"
            elif p.returncode == 0:
                r["outcome"] = "done"
            elif "calibration FAILED" in out:
                r["outcome"] = "failed"
                r["detail"] = re.search(r"calibration FAILED: (.*)", out).group(1)
            else:
                r["outcome"] = "unanswered"
                r["detail"] = out.strip().splitlines()[-1] if out.strip() else f"exit {p.returncode}"
            if r["outcome"] == "done" and r["aborted"]:
                r["aborted"] = False  # DONE before the Ctrl-C
        th = threading.Thread(target=finish, daemon=True)
        th.start()
        return th

    # ---- the run ----------------------------------------------------------------------------
    def run_soak(self):
        self.hosts = None
        if self.a.hosts == "netns" or (self.a.hosts == "auto" and Hosts.possible()):
            self.hosts = Hosts()
        try:
            return self.run_on_hosts()
        finally:
            if self.hosts:
                self.hosts.remove()

    def run_on_hosts(self):
        self.run = tempfile.mkdtemp(prefix="uwb_soak_")
        os.makedirs(os.path.join(self.run, "state"))
        self.cfg = os.path.join(self.run, "deploy.yaml")
        self.env = dict(os.environ, ROS_DOMAIN_ID=str(self.a.domain), UWB_RUN_DIR=self.run)
        self.env.pop("ROS_DISCOVERY_SERVER", None)
        self.discovery = None
        if self.hosts:
            self.hosts.make()
            server = f"{self.hosts.ip_of('discovery')}:11811"
            self.env.update(ROS_DISCOVERY_SERVER=server, UWB_PARTICIPANT_PROFILE="udp_only")
            self.discovery = subprocess.Popen(
                [IP, "netns", "exec", self.hosts.ns["discovery"], "fastdds", "discovery", "-i", "0", "-l",
                 self.hosts.ip_of("discovery"), "-p", "11811"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                start_new_session=True)
            time.sleep(1.0)
        with open(self.cfg, "w") as f:
            f.write(deployment(self.a.domain, self.run, self.hosts.ns if self.hosts else None, self.a.bin))
        where = (f"{len(HOSTS)} hosts (network namespaces {self.hosts.tag}h1..), Discovery Server {server}"
                 if self.hosts else "loopback")
        print(f"soak: seed {self.a.seed}, {self.a.minutes} min, domain {self.a.domain}, {where}, run folder {self.run}",
              flush=True)
        observers = [self.spawn(self.ctl("echo", topic), sink) for topic, sink in
                     [("ranges", self.on_ranges), ("tags", self.on_tags), ("anchors", self.on_anchors),
                      ("status", self.on_status)]]
        self.launch = self.spawn([os.path.join(self.a.bin, "uwb_launch"), self.cfg, "--quiet"], self.on_launch)
        # Up: fixes of every tag and a map.
        deadline = time.time() + 90
        while time.time() < deadline:
            with self.lock:
                tags = {k[0] for k, n in self.fixes.items()}
                up = len(tags) == len(TAGS) and self.maps
            if up or self.launch.poll() is not None:
                break
            time.sleep(0.5)
        if not up:
            print("soak: the deployment did not come up:\n" + "\n".join(self.launch_log[-30:]), file=sys.stderr)
            self.stop(observers)
            return 2
        time.sleep(5)  # every shard settled
        self.begin = time.time()
        end = self.begin + 60.0 * self.a.minutes
        print(f"soak: up after {self.begin - deadline + 90:.1f} s; faults until {time.strftime('%H:%M:%S', time.localtime(end))}",
              flush=True)
        turn = 0
        next_fault = self.begin + self.rng.uniform(3, 6)
        next_request = self.begin + self.rng.uniform(2, 8)
        next_sample = self.begin
        next_state = self.begin
        threads = []
        while time.time() < end - 8:  # the last seconds: no new fault, fixes in flight
            now = time.time()
            if now >= next_sample:
                self.sample_proc()
                next_sample = now + 5.0
            if now >= next_state:
                self.check_state_file()
                next_state = now + 2.0
            if now >= next_request:
                after_solving = self.rng.random() < 0.3
                abort = self.rng.uniform(1.0, 4.0) if self.rng.random() < 0.25 else None
                threads.append(self.request(after_solving, abort))
                next_request = time.time() + self.rng.uniform(6, 16)
            if now >= next_fault:
                if turn % 2 == 0:
                    self.kill(PARTICIPANTS[(turn // 2) % len(PARTICIPANTS)])
                elif self.hosts and turn % 6 == 3:
                    self.partition(PARTITIONED[(turn // 6) % len(PARTITIONED)])
                else:
                    self.device_fault()
                turn += 1
                next_fault = time.time() + self.rng.uniform(6, 12)
            time.sleep(0.1)
        while time.time() < end:
            self.sample_proc()
            time.sleep(1.0)
        for th in threads:
            th.join(REQUEST_TIMEOUT_S + 30)
        self.check_state_file()
        self.stop(observers)
        return self.report()

    def stop(self, observers):
        if self.launch.poll() is None:
            self.launch.send_signal(signal.SIGTERM)
            try:
                self.launch.wait(20)
            except subprocess.TimeoutExpired:
                os.killpg(self.launch.pid, signal.SIGKILL)
        time.sleep(1.0)
        for p in observers:
            p.send_signal(signal.SIGINT)
            try:
                p.wait(5)
            except subprocess.TimeoutExpired:
                p.kill()
        if self.discovery:
            self.discovery.terminate()
            try:
                self.discovery.wait(5)
            except subprocess.TimeoutExpired:
                self.discovery.kill()

    # ---- the report -------------------------------------------------------------------------
    def in_window(self, stamp):
        """The first window holding `stamp`, or None."""
        return next((w for w in self.windows if w["start"] <= stamp <= w["start"] + w["length"]), None)

    def report(self):
        begin, end = self.begin, self.begin + 60.0 * self.a.minutes - 3.0
        due_out = missing_out = twice_out = missing_in = twice_in = 0
        outside = []  # the first updates outside the windows not fixed exactly once
        for key, n in self.due.items():
            stamp = float(key[1])
            if n < 3 or not begin <= stamp < end:
                continue
            fixes = self.fixes.get(key, 0)
            w = self.in_window(stamp)
            if w is not None:
                missing_in += fixes == 0
                twice_in += fixes > 1
                w["missing"] = w.get("missing", 0) + (fixes == 0)
                w["fixed_twice"] = w.get("fixed_twice", 0) + (fixes > 1)
                continue
            due_out += 1
            missing_out += fixes == 0
            twice_out += fixes > 1
            if fixes != 1 and len(outside) < 50:
                before = [f for f in self.faults if f["at"] <= stamp]
                outside.append({"tag": f"{key[0]:04x}", "stamp": stamp, "fixes": fixes,
                                "last_fault": f"{before[-1]['kind']} {before[-1]['target']} "
                                              f"{stamp - before[-1]['at']:.1f} s before" if before else None})
        unmatched = sum(1 for k in self.fixes if k not in self.due and begin <= float(k[1]) < end)
        top, out_of_order = 0, []
        for t, cid in self.maps:
            if cid < top:
                out_of_order.append({"at": round(t, 3), "calibration_id": cid, "after": top})
            top = max(top, cid)
        rss, fds = self.slopes()
        unexpected = [{"at": round(t, 3), "process": n, "pid": p, "how": how} for t, n, p, how in self.ended
                      if p not in self.killed and t < begin + 60.0 * self.a.minutes]
        sent = [r for r in self.requests if r.get("outcome") != "interrupted before its START"]
        answered = [r for r in sent if r.get("outcome") in ("done", "failed", "aborted")]
        r = {
            "seed": self.a.seed, "minutes": self.a.minutes,
            "hosts": (f"{len(HOSTS)} network namespaces, Discovery Server" if self.hosts else "loopback (one host)"),
            "not_run": ([] if self.hosts else ["network partition of a host (needs network namespaces)"]) +
                       ["clock step on a host (needs a host of its own clock)"],
            "faults": len(self.faults),
            "faults_by_kind": {k: sum(1 for f in self.faults if f["kind"] == k) for k in
                               sorted({f["kind"] for f in self.faults})},
            "requests": len(sent),
            "requests_interrupted_before_start": len(self.requests) - len(sent),
            "requests_done": sum(1 for x in self.requests if x.get("outcome") == "done"),
            "requests_failed": sum(1 for x in self.requests if x.get("outcome") == "failed"),
            "requests_aborted": sum(1 for x in self.requests if x.get("outcome") == "aborted"),
            "requests_unanswered": len(sent) - len(answered),
            "maps": len(self.maps), "maps_out_of_order": len(out_of_order),
            "state_file_reads": len(self.state_ids), "state_file_errors": len(self.state_errors),
            "updates_due": due_out, "missing_outside_windows": missing_out,
            "fixed_twice_outside_windows": twice_out,
            "missing_inside_windows": missing_in, "fixed_twice_inside_windows": twice_in,
            "fixes_without_a_seen_update": unmatched,
            "windows": self.windows,
            "rss_slope_mib_per_hour": rss, "fd_slope_per_hour": fds,
            "unexpected_exits": len(unexpected),
            "details": {"fault_list": self.faults, "request_list": self.requests, "maps_out_of_order": out_of_order,
                        "state_file_errors": self.state_errors, "unexpected_exits": unexpected,
                        "outside_windows_not_once": outside,
                        "slope_from_s": self.slope_from - begin},
        }
        os.makedirs(self.a.out, exist_ok=True)
        with open(os.path.join(self.a.out, "report.json"), "w") as f:
            json.dump(r, f, indent=1)
        with open(os.path.join(self.a.out, "launch.log"), "w") as f:
            f.write("\n".join(self.launch_log) + "\n")
        ok = (r["requests_unanswered"] == 0 and r["maps_out_of_order"] == 0 and r["state_file_errors"] == 0
              and missing_out == 0 and twice_out == 0 and r["unexpected_exits"] == 0 and due_out > 0)
        summary = {k: r[k] for k in ("minutes", "faults", "requests", "requests_unanswered", "maps_out_of_order",
                                     "state_file_errors", "updates_due", "missing_outside_windows",
                                     "fixed_twice_outside_windows", "missing_inside_windows",
                                     "fixed_twice_inside_windows", "unexpected_exits")}
        print("soak: " + json.dumps(summary), flush=True)
        print(f"soak: {'PASSED' if ok else 'FAILED'}; report {os.path.join(self.a.out, 'report.json')}", flush=True)
        return 0 if ok else 1

    def slopes(self):
        """Per process: the least-squares slope of RSS (MiB/h) and descriptors (/h) of its longest-lived
        incarnation, over the samples after the warm-up."""
        run_s = 60.0 * self.a.minutes
        self.slope_from = self.begin + (300.0 if run_s >= 600 else run_s / 5.0)
        best = {}
        for (name, pid), s in self.samples.items():
            s = [x for x in s if x[0] >= self.slope_from]
            if len(s) >= 3 and (name not in best or len(s) > len(best[name])):
                best[name] = s
        rss, fds = {}, {}
        for name, s in sorted(best.items()):
            t0 = s[0][0]
            ts = [(x[0] - t0) / 3600.0 for x in s]
            for out, col in ((rss, 1), (fds, 2)):
                ys = [x[col] for x in s]
                mt, my = sum(ts) / len(ts), sum(ys) / len(ys)
                var = sum((t - mt) ** 2 for t in ts)
                out[name] = round(sum((t - mt) * (y - my) for t, y in zip(ts, ys)) / var, 3) if var > 0 else 0.0
        return rss, fds


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--minutes", type=float, default=float(os.environ.get("SOAK_MINUTES", 10)))
    ap.add_argument("--seed", type=int, default=int(os.environ.get("SOAK_SEED", 34)))
    ap.add_argument("--domain", type=int, default=176)  # tests/support/domains.hpp: kSoak
    ap.add_argument("--bin", default="build/bin")
    ap.add_argument("--out", default="build/soak")
    ap.add_argument("--hosts", choices=["auto", "netns", "loopback"], default=os.environ.get("SOAK_HOSTS", "auto"),
                    help="network-namespace hosts (auto: where they can be made), or loopback")
    a = ap.parse_args()
    a.bin = os.path.abspath(a.bin)
    for exe in ("uwb_launch", "uwb_ctl", "uwb_sim", "uwb_bridge", "uwb_calibrator", "uwb_localizer"):
        if not os.access(os.path.join(a.bin, exe), os.X_OK):
            print(f"soak: {a.bin}/{exe} is missing (make build-demo)", file=sys.stderr)
            return 2
    return Soak(a).run_soak()


if __name__ == "__main__":
    sys.exit(main())
