#!/usr/bin/env python3
"""Checks deploy/Dockerfile and deploy/compose.yaml on a machine without a container engine.

  check_dockerfile.py --source REPO --bin-dir BUILD/bin

- The Dockerfile parses: known instructions, continuation lines, FROM first (Debian 12), JSON
  ENTRYPOINT/CMD, COPY sources that exist in the build context and are not ignored by
  deploy/Dockerfile.dockerignore, CMake options that the top-level CMakeLists.txt defines, a
  non-root USER created by an earlier RUN.
- Every Debian package it installs (its own apt-get install lines and scripts/setup.sh's list when
  it runs that script) exists for this Debian release (apt-cache), and the base image is that
  release (bookworm = 12).
- The entrypoint it installs is deploy/entrypoint.sh, and each of its roles runs the executable of
  this build (UWB_BIN_DIR=--bin-dir, `--help`) that CMake installs into /opt/uwb/bin.
- compose.yaml: every service builds deploy/Dockerfile or uses its image, runs a role the entrypoint
  knows, every participant has UWB_PARTICIPANT_PROFILE=udp_only (a profile of qos/uwb_profiles.xml
  with UDPv4 only), mounted files exist, and the Discovery Server's fixed address is in the
  network's subnet and is the one the file's ROS_DISCOVERY_SERVER example names.
- The deployment files the image and compose mount load (the participants' loader, through
  `uwb_ctl --config FILE echo`, which exits 2 on a bad file).

Exit 0 when everything holds; otherwise 1 with one line per problem.
"""
import argparse
import fnmatch
import ipaddress
import json
import os
import re
import shlex
import subprocess
import sys
import xml.etree.ElementTree as ET

INSTRUCTIONS = {"FROM", "RUN", "CMD", "LABEL", "EXPOSE", "ENV", "ADD", "COPY", "ENTRYPOINT", "VOLUME",
                "USER", "WORKDIR", "ARG", "ONBUILD", "STOPSIGNAL", "HEALTHCHECK", "SHELL", "MAINTAINER"}
ROLES_TO_PROGRAMS = {"devices": "uwb_launch", "launch": "uwb_launch", "bridge": "uwb_bridge",
                     "calibrator": "uwb_calibrator", "localizer": "uwb_localizer", "sim": "uwb_sim",
                     "ctl": "uwb_ctl"}
PROBLEMS = []


def problem(msg):
    PROBLEMS.append(msg)
    print("PROBLEM: " + msg)


def ok(msg):
    print("ok: " + msg)


def parse_dockerfile(path):
    """Returns [(line_no, INSTRUCTION, arguments)] of the logical lines."""
    out = []
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    current, start = None, 0
    for no, raw in enumerate(lines, 1):
        stripped = raw.strip()
        if current is None:
            if not stripped or stripped.startswith("#"):
                continue
            current, start = "", no
        elif stripped.startswith("#"):
            continue  # comment lines inside a continuation are dropped by the parser
        if stripped.endswith("\\"):
            current += stripped[:-1] + " "
            continue
        current += stripped
        word, _, rest = current.partition(" ")
        if word.upper() not in INSTRUCTIONS:
            problem(f"{path}:{start}: unknown instruction '{word}'")
        elif word != word.upper():
            problem(f"{path}:{start}: instruction '{word}' is not upper case")
        out.append((start, word.upper(), rest.strip()))
        current = None
    if current is not None:
        problem(f"{path}: ends inside a continuation line")
    return out


def dockerignore_patterns(path):
    if not os.path.exists(path):
        return []
    pats = []
    for line in open(path, encoding="utf-8"):
        line = line.strip()
        if line and not line.startswith("#"):
            pats.append(line.rstrip("/"))
    return pats


def ignored(rel, patterns):
    for p in patterns:
        p = p.replace("**/", "")
        if fnmatch.fnmatch(rel, p) or fnmatch.fnmatch(rel.split("/")[0], p):
            return True
    return False


def apt_candidates(pkgs):
    """{package: candidate version or None} from one `apt-cache policy` call."""
    r = subprocess.run(["apt-cache", "policy"] + list(pkgs), capture_output=True, text=True, timeout=300)
    found, current = {}, None
    for line in r.stdout.split("\n"):
        m = re.match(r"^(\S+):$", line)
        if m:
            current = m.group(1).split(":")[0]
            continue
        m = re.match(r"^\s+Candidate:\s*(\S+)", line)
        if m and current:
            found[current] = None if m.group(1) == "(none)" else m.group(1)
    return {p: found.get(p) for p in pkgs}


def setup_packages(setup_sh):
    text = open(setup_sh, encoding="utf-8").read()
    m = re.search(r"PACKAGES=\((.*?)\)", text, re.S)
    if not m:
        problem(f"{setup_sh}: no PACKAGES=( ... ) list")
        return []
    body = "\n".join(l.split("#")[0] for l in m.group(1).split("\n"))
    return body.split()


def apt_installs(run_args):
    pkgs = []
    for cmd in re.split(r"&&|;|\|\|", run_args):
        words = shlex.split(cmd)
        if len(words) >= 2 and words[0] in ("apt-get", "apt") and "install" in words:
            pkgs += [w for w in words[words.index("install") + 1:] if not w.startswith("-")]
    return pkgs


def cmake_options(cmakelists):
    return set(re.findall(r"option\((\w+)", open(cmakelists, encoding="utf-8").read()))


def check_dockerfile(src, bin_dir):
    dockerfile = os.path.join(src, "deploy", "Dockerfile")
    instrs = parse_dockerfile(dockerfile)
    ok(f"{dockerfile}: {len(instrs)} instructions")
    first = next((i for i in instrs if i[1] != "ARG"), None)
    if first is None or first[1] != "FROM":
        problem("the first instruction (after ARG) is not FROM")
    else:
        image = first[2].split()[0]
        if not re.fullmatch(r"debian:(bookworm|12)([.\-][\w.\-]*)?", image):
            problem(f"base image {image} is not Debian 12 (debian:bookworm)")
        else:
            ok(f"base image {image}")
    patterns = dockerignore_patterns(os.path.join(src, "deploy", "Dockerfile.dockerignore"))
    options = cmake_options(os.path.join(src, "CMakeLists.txt"))
    packages, users, user, entrypoint, installed_entrypoint, runs_setup = [], set(), None, None, {}, False
    for no, ins, args in instrs:
        if ins in ("COPY", "ADD"):
            words = [w for w in shlex.split(args) if not w.startswith("--")]
            for s in words[:-1]:
                path = os.path.normpath(os.path.join(src, s))
                rel = os.path.relpath(path, src)
                if not os.path.exists(path):
                    problem(f"Dockerfile:{no}: COPY source {s} is not in the build context")
                elif rel != "." and ignored(rel, patterns):
                    problem(f"Dockerfile:{no}: COPY source {s} is excluded by Dockerfile.dockerignore")
        elif ins == "RUN":
            packages += apt_installs(args)
            if "setup.sh" in args:
                runs_setup = True
            for m in re.finditer(r"useradd\b[^&;]*?\s([a-z_][a-z0-9_-]*)\s*(?:&&|;|$)", args):
                users.add(m.group(1))
            for m in re.finditer(r"-D(\w+)=", args):
                if m.group(1).startswith("UWB_") and m.group(1) not in options:
                    problem(f"Dockerfile:{no}: -D{m.group(1)} is not an option of CMakeLists.txt")
            for m in re.finditer(r"install\s+(?:(?:-\S+|\d{3,4})\s+)*(\S*deploy/entrypoint\.sh)\s+(\S+)", args):
                installed_entrypoint[m.group(2)] = m.group(1)
            for m in re.finditer(r"install\s+(?:(?:-\S+|\d{3,4})\s+)*(\S+\.yaml)\s+(\S+)", args):
                rel = m.group(1).split("/uwb-autocal/", 1)[-1]
                if not os.path.exists(os.path.join(src, rel)):
                    problem(f"Dockerfile:{no}: installs {rel}, which does not exist")
        elif ins == "USER":
            user = args.split(":")[0]
        elif ins in ("ENTRYPOINT", "CMD"):
            try:
                value = json.loads(args)
                assert isinstance(value, list) and all(isinstance(v, str) for v in value)
            except (ValueError, AssertionError):
                problem(f"Dockerfile:{no}: {ins} is not a JSON array of strings (exec form)")
                continue
            if ins == "ENTRYPOINT":
                entrypoint = value
            elif value and value[0] not in ROLES_TO_PROGRAMS and value[0] != "discovery":
                problem(f"Dockerfile:{no}: CMD role {value[0]} is not an entrypoint role")
        elif ins == "ENV":
            m = re.search(r"UWB_PARTICIPANT_PROFILE=(\S+)", args)
            if m and m.group(1) not in participant_profiles(src):
                problem(f"Dockerfile:{no}: UWB_PARTICIPANT_PROFILE={m.group(1)} is no profile of qos/uwb_profiles.xml")
    if user in (None, "root", "0"):
        problem("the image runs as root (no USER, or USER root)")
    elif user not in users:
        problem(f"USER {user} is not created by a RUN useradd before it")
    else:
        ok(f"runs as the unprivileged user {user}")
    if not entrypoint or entrypoint[0] not in installed_entrypoint:
        problem("ENTRYPOINT is not deploy/entrypoint.sh installed by a RUN install")
    else:
        ok(f"ENTRYPOINT {entrypoint[0]} = deploy/entrypoint.sh")
    if runs_setup:
        packages += setup_packages(os.path.join(src, "scripts", "setup.sh"))
    check_packages(packages)
    check_entrypoint_roles(src, bin_dir)


def check_packages(packages):
    if not packages:
        problem("the Dockerfile installs no Debian packages")
        return
    release = ""
    if os.path.exists("/etc/os-release"):
        m = re.search(r'^VERSION_CODENAME=(\w+)', open("/etc/os-release").read(), re.M)
        release = m.group(1) if m else ""
    if release != "bookworm":
        problem(f"this machine is not Debian 12 ({release or 'unknown'}): package existence cannot be checked here")
        return
    candidates = apt_candidates(sorted(set(packages)))
    missing = [p for p, v in candidates.items() if v is None]
    if missing:
        problem("Debian 12 has no package " + ", ".join(missing))
    else:
        ok(f"all {len(set(packages))} Debian packages exist in bookworm (apt-cache policy)")


def check_entrypoint_roles(src, bin_dir):
    entry = os.path.join(src, "deploy", "entrypoint.sh")
    if not os.access(entry, os.X_OK):
        problem(f"{entry} is not executable")
        return
    text = open(entry, encoding="utf-8").read()
    env = dict(os.environ, UWB_BIN_DIR=bin_dir, UWB_CONFIG=os.path.join(src, "deploy", "demo.yaml"))
    for role, program in ROLES_TO_PROGRAMS.items():
        if not re.search(rf"^\s*{role}\)\s.*\brun {program}\b", text, re.M):
            problem(f"entrypoint.sh: role {role} does not run {program}")
            continue
        r = subprocess.run([entry, role, "--help"], env=env, capture_output=True, text=True, timeout=30)
        if r.returncode != 0 or program not in (r.stdout + r.stderr):
            problem(f"entrypoint.sh {role} --help (UWB_BIN_DIR={bin_dir}) exited {r.returncode}: "
                    f"{(r.stdout + r.stderr).strip()[:200]}")
    if not re.search(r"^\s*discovery\)", text, re.M) or "fast-discovery-server" not in text:
        problem("entrypoint.sh has no discovery role running fast-discovery-server")
    elif subprocess.run(["sh", "-c", "command -v fast-discovery-server"], capture_output=True).returncode != 0:
        problem("fast-discovery-server (fastdds-tools) is not installed here")
    r = subprocess.run([entry, "nonsense"], env=env, capture_output=True, text=True, timeout=30)
    if r.returncode != 2:
        problem(f"entrypoint.sh nonsense exited {r.returncode}, expected 2")
    ok(f"entrypoint roles run the executables of {bin_dir}")


def participant_profiles(src):
    ns = {"f": "http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"}
    root = ET.parse(os.path.join(src, "qos", "uwb_profiles.xml")).getroot()
    profiles = {}
    transports = {t.findtext("f:transport_id", namespaces=ns): t.findtext("f:type", namespaces=ns)
                  for t in root.iter("{%s}transport_descriptor" % ns["f"])}
    for p in root.iter("{%s}participant" % ns["f"]):
        rtps = p.find("f:rtps", ns)
        builtin = rtps.findtext("f:useBuiltinTransports", default="true", namespaces=ns) if rtps is not None else "true"
        user = [transports.get(t.text) for t in p.iter("{%s}transport_id" % ns["f"])]
        profiles[p.get("profile_name")] = {"builtin": builtin.strip() == "true", "user": user}
    return profiles


def service_role(svc):
    entry = svc.get("entrypoint") or []
    cmd = svc.get("command") or []
    if isinstance(entry, str):
        entry = shlex.split(entry)
    if isinstance(cmd, str):
        cmd = shlex.split(cmd)
    args = entry[1:] + cmd if entry else cmd
    return args[0] if args else None


def check_compose(src):
    try:
        import yaml
    except ImportError:
        problem("python3-yaml is not installed: compose.yaml cannot be checked")
        return
    path = os.path.join(src, "deploy", "compose.yaml")
    try:
        doc = yaml.safe_load(open(path, encoding="utf-8"))
    except yaml.YAMLError as e:
        problem(f"{path} does not parse: {e}")
        return
    services = doc.get("services") or {}
    if not services:
        problem("compose.yaml has no services")
        return
    profiles = participant_profiles(src)
    udp = profiles.get("udp_only")
    if udp is None or udp["builtin"] or set(udp["user"]) != {"UDPv4"}:
        problem("qos/uwb_profiles.xml: udp_only is not a UDPv4-only profile (no builtin transports)")
    roles = set()
    base = os.path.dirname(path)
    discovery_ip = None
    for name, svc in services.items():
        build = svc.get("build")
        if build:
            ctx = os.path.normpath(os.path.join(base, build.get("context", ".")))
            df = os.path.join(ctx, build.get("dockerfile", "Dockerfile"))
            if os.path.normpath(df) != os.path.join(src, "deploy", "Dockerfile"):
                problem(f"compose service {name} builds {df}, not deploy/Dockerfile")
        elif not svc.get("image"):
            problem(f"compose service {name} has neither build nor image")
        role = service_role(svc)
        if role not in ROLES_TO_PROGRAMS and role != "discovery":
            problem(f"compose service {name} runs role {role!r}, which entrypoint.sh does not know")
            continue
        roles.add(role)
        env = svc.get("environment") or {}
        if isinstance(env, list):
            env = dict(e.split("=", 1) for e in env)
        if role == "discovery":
            discovery_ip = env.get("UWB_DISCOVERY_LISTEN")
            fixed = ((svc.get("networks") or {}).get("uwb") or {}).get("ipv4_address")
            if not discovery_ip or discovery_ip != fixed:
                problem(f"compose service {name}: UWB_DISCOVERY_LISTEN {discovery_ip} is not its ipv4_address {fixed}")
            if "discovery-server" not in (svc.get("profiles") or []):
                problem(f"compose service {name}: the Discovery Server is not optional (profile discovery-server)")
        elif env.get("UWB_PARTICIPANT_PROFILE") != "udp_only":
            problem(f"compose service {name}: UWB_PARTICIPANT_PROFILE is {env.get('UWB_PARTICIPANT_PROFILE')!r}, not udp_only")
        elif "ROS_DISCOVERY_SERVER" not in env:
            problem(f"compose service {name}: no ROS_DISCOVERY_SERVER passed through (Discovery Server mode)")
        for v in svc.get("volumes") or []:
            host = v.split(":")[0] if isinstance(v, str) else v.get("source", "")
            if host.startswith(".") or host.startswith("/"):
                if not os.path.exists(os.path.normpath(os.path.join(base, host))):
                    problem(f"compose service {name}: mounted {host} does not exist")
    for needed in ("devices", "calibrator", "localizer", "discovery"):
        if needed not in roles:
            problem(f"compose.yaml has no service running the {needed} role")
    subnets = [c.get("subnet") for c in (((doc.get("networks") or {}).get("uwb") or {}).get("ipam") or {}).get("config", [])]
    if discovery_ip:
        if not any(s and ipaddress.ip_address(discovery_ip) in ipaddress.ip_network(s) for s in subnets):
            problem(f"the Discovery Server address {discovery_ip} is in no subnet of network uwb ({subnets})")
        if f"ROS_DISCOVERY_SERVER={discovery_ip}:" not in open(path, encoding="utf-8").read():
            problem(f"compose.yaml does not show ROS_DISCOVERY_SERVER={discovery_ip}:<port> for the server mode")
    ok(f"{path}: {len(services)} services ({', '.join(services)})")


def check_deployments(src, bin_dir):
    for rel in ("deploy/compose.deployment.yaml", "deploy/demo.yaml"):
        path = os.path.join(src, rel)
        # Domain 189 (tests/support/domains.hpp, deploy range) has nobody on it: exit 1 after the
        # timeout means the file loaded; 2 is a configuration error.
        r = subprocess.run([os.path.join(bin_dir, "uwb_ctl"), "--config", path, "--domain", "189", "echo", "status",
                            "--count", "1", "--timeout", "0.1"], capture_output=True, text=True, timeout=30)
        if r.returncode not in (0, 1):
            problem(f"{rel} does not load (uwb_ctl exit {r.returncode}): {(r.stdout + r.stderr).strip()[:300]}")
        else:
            ok(f"{rel} loads")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--source", required=True, help="the repository")
    ap.add_argument("--bin-dir", required=True, help="the build's bin folder")
    a = ap.parse_args()
    src, bin_dir = os.path.abspath(a.source), os.path.abspath(a.bin_dir)
    check_dockerfile(src, bin_dir)
    check_compose(src)
    check_deployments(src, bin_dir)
    if PROBLEMS:
        print(f"{len(PROBLEMS)} problem(s)")
        return 1
    print("container files OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
