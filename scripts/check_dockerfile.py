#!/usr/bin/env python3
"""What a container engine cannot check in deploy/Dockerfile and the compose files (make test).

  check_dockerfile.py --source REPO

`make test-containers` (scripts/test_containers.sh) builds the image with podman and runs the
compose deployment: whether the Dockerfile parses, its packages exist, its files are in the build
context, the image runs as a non-root user, the entrypoint's roles start, the mounts exist and the
participants talk is proven there. What stays here is what a build and a run pass silently:

- every -DUWB_* option the Dockerfile gives CMake is an option of CMakeLists.txt (CMake only warns
  about an unused variable, and the build goes on without it);
- every participant of deploy/compose.yaml runs the `udp_only` profile, and that profile of
  qos/uwb_profiles.xml is UDPv4 only (on a compose bridge network every profile works; udp_only
  keeps them working when the network mode changes to host, deploy/README.md "The /dev/shm trap");
- the compose files use no `${VAR:-}` (an empty default): podman-compose 1.0.3 (Debian 12) passes
  it on literally, and a literal `ROS_DISCOVERY_SERVER=${ROS_DISCOVERY_SERVER:-}` made every
  participant a Discovery Server client of nobody: they ran and never heard each other.

Exit 0 when everything holds; otherwise 1 with one line per problem.
"""
import argparse
import glob
import os
import re
import sys
import xml.etree.ElementTree as ET

PROBLEMS = []


def problem(msg):
    PROBLEMS.append(msg)
    print("PROBLEM: " + msg)


def ok(msg, since=0):
    """Prints msg unless a problem was found since PROBLEMS had `since` entries."""
    if len(PROBLEMS) == since:
        print("ok: " + msg)


def check_cmake_options(src):
    n = len(PROBLEMS)
    options = set(re.findall(r"option\((\w+)", open(os.path.join(src, "CMakeLists.txt"), encoding="utf-8").read()))
    options |= set(re.findall(r"set\((\w+)\s[^)]*CACHE", open(os.path.join(src, "CMakeLists.txt"), encoding="utf-8").read()))
    used = set(re.findall(r"-D(UWB_\w+)=", open(os.path.join(src, "deploy", "Dockerfile"), encoding="utf-8").read()))
    for name in sorted(used - options):
        problem(f"deploy/Dockerfile: -D{name} is not an option of CMakeLists.txt")
    ok(f"deploy/Dockerfile: CMake options {', '.join(sorted(used)) or '(none)'} exist", n)


def udp_only_profile_is_udp_only(src):
    ns = {"f": "http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"}
    root = ET.parse(os.path.join(src, "qos", "uwb_profiles.xml")).getroot()
    transports = {t.findtext("f:transport_id", namespaces=ns): t.findtext("f:type", namespaces=ns)
                  for t in root.iter("{%s}transport_descriptor" % ns["f"])}
    for p in root.iter("{%s}participant" % ns["f"]):
        if p.get("profile_name") != "udp_only":
            continue
        rtps = p.find("f:rtps", ns)
        builtin = rtps.findtext("f:useBuiltinTransports", default="true", namespaces=ns) if rtps is not None else "true"
        user = {transports.get(t.text) for t in p.iter("{%s}transport_id" % ns["f"])}
        return builtin.strip() == "false" and user == {"UDPv4"}
    return False


def check_compose(src):
    try:
        import yaml
    except ImportError:
        problem("python3-yaml is not installed: compose.yaml cannot be checked")
        return
    if not udp_only_profile_is_udp_only(src):
        problem("qos/uwb_profiles.xml: udp_only is not a UDPv4-only profile (no builtin transports)")
    path = os.path.join(src, "deploy", "compose.yaml")
    services = (yaml.safe_load(open(path, encoding="utf-8")) or {}).get("services") or {}
    n = len(PROBLEMS)
    for name, svc in services.items():
        env = svc.get("environment") or {}
        if isinstance(env, list):
            env = dict(e.split("=", 1) if "=" in e else (e, None) for e in env)
        if env.get("UWB_PARTICIPANT_PROFILE") != "udp_only":
            problem(f"deploy/compose.yaml: service {name} has UWB_PARTICIPANT_PROFILE "
                    f"{env.get('UWB_PARTICIPANT_PROFILE')!r}, not udp_only")
    ok(f"deploy/compose.yaml: every service ({', '.join(services)}) runs the udp_only profile", n)
    n = len(PROBLEMS)
    for f in sorted(glob.glob(os.path.join(src, "deploy", "compose*.yaml"))):
        for no, line in enumerate(open(f, encoding="utf-8"), 1):
            code = line.split("#", 1)[0]
            for m in re.finditer(r"\$\{(\w+):?-\}", code):
                problem(f"{os.path.relpath(f, src)}:{no}: ${{{m.group(1)}:-}} (an empty default): podman-compose "
                        f"1.0.3 passes it on literally; leave the variable out instead")
    ok("deploy/compose*.yaml: no empty ${VAR:-} defaults", n)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--source", required=True, help="the repository")
    a = ap.parse_args()
    src = os.path.abspath(a.source)
    check_cmake_options(src)
    check_compose(src)
    if PROBLEMS:
        print(f"{len(PROBLEMS)} problem(s)")
        return 1
    print("container files OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
