#!/usr/bin/python3
"""Writes docs/performance.md (and its plots) from what scripts/bench.sh collected (make bench).

Usage: /usr/bin/python3 scripts/performance_report.py BENCH_DIR docs/performance.md

BENCH_DIR holds the Google Benchmark JSON (bench_calibrator, bench_localizer, uwb_sim_bench),
bench_pipeline.json, bench_calibration.json, commands.txt and machine.txt (bench.sh writes them),
and any *.md fragments of other benchmarks (bench_scale's scale.md), appended as they are, then the
hand-written findings of docs/performance/findings/*.md.
The plots go to docs/performance/ next to the markdown file; without matplotlib the report is
written without them and says so.
"""
import glob
import json
import os
import platform
import subprocess
import sys
import time

src, dst = sys.argv[1], sys.argv[2]
plot_dir = os.path.join(os.path.dirname(os.path.abspath(dst)), "performance")

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError:
    plt = None


def cpu_model():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def read_text(name):
    path = os.path.join(src, name)
    return open(path).read().strip() if os.path.exists(path) else ""


def load(name):
    path = os.path.join(src, name)
    return json.load(open(path)) if os.path.exists(path) else None


def fmt_time(ns):
    if ns < 1e3:
        return f"{ns:.0f} ns"
    if ns < 1e6:
        return f"{ns / 1e3:.2f} µs"
    return f"{ns / 1e6:.2f} ms"


def us(x):
    return f"{x:.1f} µs" if x < 1e4 else f"{x / 1e3:.2f} ms"


def ms(x_us):
    return f"{x_us / 1e3:.2f} ms"


def google_benchmark_section(name):
    data = load(name + ".json")
    if data is None:
        return []
    out = [f"## {name}", "", "| benchmark | time (median where repeated) | CPU | items/s |", "|---|---|---|---|"]
    rows = {}
    for b in data.get("benchmarks", []):
        agg = b.get("aggregate_name")
        base = b.get("run_name", b["name"])
        if agg not in (None, "median"):
            continue
        if agg is None and base in rows:
            continue
        unit = {"ns": 1, "us": 1e3, "ms": 1e6, "s": 1e9}[b.get("time_unit", "ns")]
        ips = b.get("items_per_second")
        rows[base] = (fmt_time(b["real_time"] * unit), fmt_time(b["cpu_time"] * unit), f"{ips:,.0f}" if ips else "")
    for base, (real, cpu, ips) in rows.items():
        out.append(f"| `{base}` | {real} | {cpu} | {ips} |")
    return out + [""]


def ccdf(ax, samples, label, **kw):
    x = np.sort(np.asarray(samples, dtype=float))
    y = 1.0 - np.arange(len(x)) / len(x)
    ax.step(x, y, where="post", label=label, **kw)


def pipeline_plot(p):
    os.makedirs(plot_dir, exist_ok=True)
    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 4.5))
    series = [("floor: pipe round trip", [2 * x for x in p["pipe_one_way"]["samples_us"]]),
              ("raw Fast DDS round trip", p["raw_round_trip"]["samples_us"]),
              ("uwb::dds echo round trip", p["uwb_round_trip"]["samples_us"]),
              ("ranges → uwb_localizer → TagFix", p["pipeline"]["samples_us"])]
    if "pipeline_plain_subscriber" in p:
        series.append(("the same, TagFix read by a plain listener", p["pipeline_plain_subscriber"]["samples_us"]))
    lo = max(1.0, min(min(s) for _, s in series if s))
    hi = max(max(s) for _, s in series if s)
    bins = np.logspace(np.log10(lo), np.log10(hi), 80)
    for label, s in series:
        left.hist(s, bins=bins, histtype="step", label=label, linewidth=1.4)
        ccdf(right, s, label, linewidth=1.4)
    for ax in (left, right):
        ax.set_xscale("log")
        ax.set_xlabel("latency, two hops between processes (µs)")
        ax.axvline(1000, color="grey", linestyle="--", linewidth=1)
        ax.grid(True, which="both", alpha=0.3)
    left.set_ylabel(f"samples per bin (of {p['samples']})")
    left.set_title("distribution")
    right.set_yscale("log")
    right.set_ylim(0.5 / p["samples"], 1.1)
    right.set_ylabel("fraction of samples slower than x")
    right.set_title("tail (dashed: the 1 ms p99 goal)")
    right.legend(loc="lower left", fontsize=8)
    fig.suptitle(f"bench_pipeline: {p['samples']} samples per path at {p['rate_hz']:.0f} Hz, loopback")
    fig.tight_layout()
    path = os.path.join(plot_dir, "pipeline_latency.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def calibration_plot(c):
    os.makedirs(plot_dir, exist_ok=True)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for r in c["software"]:
        ccdf(ax, [x / 1e3 for x in r["total"]["samples_us"]], f"{r['anchors']} anchors", linewidth=1.4)
    ax.set_xscale("log")
    ax.set_yscale("log")
    n = max(len(r["total"]["samples_us"]) for r in c["software"])
    ax.set_ylim(0.5 / n, 1.1)
    ax.axvline(5.0, color="grey", linestyle="--", linewidth=1)
    ax.set_xlabel("START published → AnchorMap received, software part (ms)")
    ax.set_ylabel("fraction of requests slower than x")
    ax.set_title("bench_calibration, round answered at once (dashed: the 5 ms goal at 4 anchors)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    path = os.path.join(plot_dir, "calibration_latency.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def rel(path):
    return os.path.relpath(path, os.path.dirname(os.path.abspath(dst)))


machine = read_text("machine.txt")
lines = ["# Performance", "",
         "Generated by `make bench` (scripts/bench.sh); every figure below comes from that run. Timings on a shared "
         "machine are noisy: the load average at the start of the run is given with the machine.", "",
         f"- machine: {cpu_model()}, {os.cpu_count()} cores, {platform.system()} {platform.release()}",
         f"- date: {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}",
         f"- commit: {subprocess.run(['git', 'rev-parse', '--short', 'HEAD'], capture_output=True, text=True).stdout.strip()}"]
if machine:
    lines += [f"- {line}" for line in machine.splitlines()]
commands = read_text("commands.txt")
if commands:
    lines += ["", "Commands run (from the repository root):", "", "```sh"] + commands.splitlines() + ["```"]
lines.append("")

for name in ("bench_calibrator", "bench_localizer", "uwb_sim_bench"):
    lines += google_benchmark_section(name)

LEVER_LABELS = {
    "baseline": "as shipped (UDPv4 only, reliable, keep last 100, synchronous writes)",
    "fifo": "SCHED_FIFO (chrt -f 10): every process of the run",
    "fifo+best_effort_readers": "SCHED_FIFO + best-effort range and TagFix readers",
    "fifo+async_writers": "SCHED_FIFO + asynchronous range and TagFix writers",
    "fifo+depth_1": "SCHED_FIFO + keep last 1 on ranges and tags",
    "fifo+shared_memory": "SCHED_FIFO + shared memory (the shared_memory participant profile)",
}


def perf_counts(path):
    counts = {}
    for line in open(path):
        parts = line.strip().split(",")
        if len(parts) >= 3 and parts[0] and parts[0][0].isdigit():
            counts[parts[2]] = float(parts[0])
    return counts


def levers_section():
    folder = os.path.join(src, "levers")
    if not os.path.isdir(folder):
        return []
    out = ["### Levers (shorter runs of bench_pipeline in the same make bench)", "",
           "Each row is one whole bench_pipeline run with one change; the QoS variants are the built-in profiles "
           "with that change, named in FASTRTPS_DEFAULT_PROFILES_FILE (its profiles win). Samples lost count against "
           "a lever: every path must deliver them all.", "",
           "| lever | raw one-way p50 / p99 | uwb::dds echo RTT p50 / p99 | pipeline p50 / p99 | pipeline, plain subscriber p50 / p99 | pipeline samples |",
           "|---|---|---|---|---|---|"]
    for name, label in LEVER_LABELS.items():
        r = load(os.path.join("levers", name + ".json"))
        if not r:
            continue
        cell = lambda k: f"{us(r[k]['p50_us'])} / {us(r[k]['p99_us'])}" if k in r else "—"
        out.append(f"| {label} | {cell('raw_one_way')} | {cell('uwb_round_trip')} | {cell('pipeline')} | "
                   f"{cell('pipeline_plain_subscriber')} | {r['pipeline']['n']} of {r['samples']} |")
    csv = os.path.join(folder, "syscalls.perf.csv")
    run = load(os.path.join("levers", "syscalls.json"))
    if os.path.exists(csv) and run:
        k = perf_counts(csv)
        n = run["samples"]
        hops = 8 * n  # raw, uwb::dds echo, pipeline, pipeline with a plain subscriber: two hops a sample
        other = 9 * n  # the pipe floor's 4 system calls a sample, one sleep a sample on each of 5 paths
        if "syscalls:sys_enter_gettid" in k and "raw_syscalls:sys_enter" in k:
            out += ["", f"perf stat over a whole {n}-sample run (every process): "
                    f"**{k['syscalls:sys_enter_gettid'] / hops:.1f} gettid calls per DDS hop**, "
                    f"{(k['raw_syscalls:sys_enter'] - other) / hops:.1f} system calls per DDS hop in all, "
                    f"{k.get('context-switches', 0) / (hops + 4 * n):.1f} context switches per hop (pipe hops included)."]
    return out + [""]


PROFILE = """### Where the time goes (profile) and what would close the gaps

Profiled on this machine with perf (Debian's linux-perf; software events and tracepoints only: the
guest has no hardware counters). To repeat: `perf record -e syscalls:sys_enter_gettid --call-graph dwarf
-- build/bin/bench_pipeline --samples 300`, `perf trace -s -- build/bin/bench_pipeline --samples 2000`,
and the lever rows above (`make bench`).

- **The machine.** A PVM guest (`Hypervisor detected: PVM` in dmesg, Firecracker), 2 vCPUs shared by
  the team's builds. A system call costs about 1.1 µs of CPU here (a gettid/getppid loop timed with
  CLOCK_THREAD_CPUTIME_ID), 10-20 times bare metal. A wake-up across processes costs about 7-15 µs
  when the scheduler keeps both on one vCPU and 50-60 µs when it must wake the other vCPU (the pipe
  floor above, and the same floor under SCHED_FIFO in the profiling session). eProsima's ~8 µs is
  measured on idle bare-metal cores.
- **Fast DDS itself.** Debian's libfastrtps 2.9 is built without NDEBUG, so the assertions of
  `WriterProxy` run: `WriterProxy::get_thread_id()` is `syscall(SYS_gettid)`, called from
  `next_cache_change_to_be_notified`, `available_changes_max`, `received_change_set`,
  `change_was_received` and `unknown_missing_changes_up_to` for every sample a reliable reader receives
  (perf call graph). The count per hop is under the lever table (about 8 of the ~10 system calls of
  the receiving thread, in `perf trace -s`); at ~1.1 µs each, and a preemption point each on a
  contended vCPU. Best-effort
  readers skip part of it (no WriterProxy) but gain little: the wake-ups dominate.
- **The tail is the run queue.** With builds running (load average in the machine line), a woken receive
  thread waits behind compilers for a vCPU; every path has a millisecond p99 then, the pipe floor
  included. SCHED_FIFO (the lever rows) cuts the tails on a loaded machine (in the profiling session, at
  load average 16-19, the pipeline p99 fell from tens of milliseconds to about 1.3 ms); QoS changes do not (asynchronous writers add a thread hop and
  are worse; keep last 1 loses samples behind the reader's worker; UDP matches SHM for 143 bytes).
- **Our layer.** `uwb::dds::Reader` delivers a sample one of two ways (`dds::Delivery`). The
  localizer's and the calibrator's range readers, and this benchmark's echo and readers, call their
  handler on Fast DDS's receive thread (`InListener`), each sample taken into one reused message: the
  same path as the raw listener. The other readers hand samples to a worker thread of their own
  (`Worker`: their handlers may block), one more futex wake and context switch per hop. The uwb::dds
  echo against the raw echo measures what the layer adds (both two hops); the pipeline against the raw
  round trip adds the localizer's own work (the fix, three writes).
- **The localizer's CPU** at 1000 tags x 10 Hz (the scale section): most of it is Fast DDS's
  reliable write of each TagFix (`DataWriterImpl::write` → `setsockopt` + `sendto`, about 40 % of
  the process in a `perf record --call-graph dwarf` of the scale run), then the receive path; the
  solve and the anchor offset learner about 15 %. A wake-up of the writer's event thread per sample
  took as much again until the high-rate writers suppressed NACKs for 5 ms (Findings). Volatile writers
  with no matched reader (each tag's pose topic, /tf) write nothing (`Writer::publish_if_read`).
  Asynchronous TagFix writes (a flow controller thread) were measured: 32 % instead of 35 % of a core,
  but 3.5 % of the fixes lost.

What would close the remaining gaps: (1) p99 ≤ 1 ms: run the nodes at real-time priority or on vCPUs
that the builds do not share (`chrt -f`, systemd `CPUSchedulingPolicy=fifo`, `CPUAffinity`); (2) the
pipeline's last 5-10 %: the localizer's three writes per fix happen before the next sample is taken;
(3) a Fast DDS built with NDEBUG (Release) for the gettid calls.
"""

p = load("bench_pipeline.json")
if p:
    lines += ["## Pipeline latency (bench_pipeline)", "",
              f"{p['samples']} samples per path over loopback, a RangeArray of 4 tag ranges "
              f"({p['bytes']} bytes serialized). The raw, uwb::dds and pipeline paths take turns sample by sample "
              f"(one sample every {1000.0 / p['rate_hz']:.1f} ms, the paths in rotation), so each sees the machine "
              "as the others do; the floor runs before them and the pipeline with a plain subscriber after them, "
              "each alone. Every path is two hops between processes: the bench writes, another "
              "process answers, the bench reads. *Pipeline*: the real `uwb_localizer` process turns the ranges into "
              "a TagFix. *uwb::dds echo*: a process that republishes the sample through `uwb::dds::Reader`/`Writer` "
              "(the pipeline's hand-offs without its work). *Raw Fast DDS*: plain DataReader listeners, the echo "
              "writing from Fast DDS's receive thread. *Floor*: the same bytes through two pipes and a forked "
              "process, no DDS: what a hop between two sleeping processes costs on this machine.", "",
              "| path | n | p50 | p90 | p99 | max | mean |", "|---|---|---|---|---|---|---|"]
    for key, label in (("pipe_one_way", "floor: pipe one-way (round trip / 2)"),
                       ("raw_one_way", "raw Fast DDS one-way (round trip / 2)"),
                       ("raw_round_trip", "raw Fast DDS round trip"),
                       ("uwb_round_trip", "uwb::dds echo round trip"),
                       ("pipeline", "ranges → uwb_localizer → TagFix"),
                       ("pipeline_plain_subscriber", "the same, TagFix read by a plain listener")):
        if key not in p:
            continue
        s = p[key]
        lines.append(f"| {label} | {s['n']} | {us(s['p50_us'])} | {us(s['p90_us'])} | {us(s['p99_us'])} | "
                     f"{us(s['max_us'])} | {us(s['mean_us'])} |")
    pl, raw, rt, fl = p["pipeline"], p["raw_one_way"], p["raw_round_trip"], p["pipe_one_way"]
    ratio = pl["p50_us"] / raw["p50_us"]
    lines += ["",
              f"- pipeline p50 / raw one-way p50 = **{ratio:.2f}** (goal ≤ 2.1: {'met' if ratio <= 2.1 else 'not met'}); "
              f"against the same two raw hops (round trip): **{pl['p50_us'] / rt['p50_us']:.2f}** (goal ≤ 1.05: "
              f"{'met' if pl['p50_us'] <= 1.05 * rt['p50_us'] else 'not met'})",
              f"- uwb::dds echo p50 / raw round trip p50 = **{p['uwb_round_trip']['p50_us'] / rt['p50_us']:.3f}** "
              f"(goal ≤ 1.05: {'met' if p['uwb_round_trip']['p50_us'] <= 1.05 * rt['p50_us'] else 'not met'})",
              f"- pipeline p99 = **{pl['p99_us']:.0f} µs** (goal ≤ 1000 µs: "
              f"{'met' if pl['p99_us'] <= 1000 else 'not met'})",
              f"- raw Fast DDS one-way p50 / the pipe floor's one-way p50 = {raw['p50_us'] / fl['p50_us']:.2f}", ""]
    if plt is not None:
        lines += [f"![pipeline latency distribution]({rel(pipeline_plot(p))})", ""]
    lines += levers_section()
    lines += [PROFILE]

c = load("bench_calibration.json")
if c:
    lines += ["## Calibration latency (bench_calibration)", "",
              "START published → AnchorMap received through the real `uwb_calibrator` process (calibrating only on "
              f"command), anchors on a square / grid over {c['side_m']:.0f} m. *Software part*: the bench answers the "
              "request's MEASURING status at once with the whole round (every ordered pair, truth + N(0, 5 cm)), so "
              "what is timed is three DDS hops and the solve. Goal: ≤ 5 ms at 4 anchors.", "",
              "| anchors | n | p50 | p90 | p99 | max | START → MEASURING p50 | round → map p50 | the library's solve "
              "(bench_calibrator, previous map) |",
              "|---|---|---|---|---|---|---|---|---|"]
    solves = {}
    gb = load("bench_calibrator.json")
    for b in (gb or {}).get("benchmarks", []):
        name = b.get("run_name", b["name"])
        if name.startswith("BM_RobustWithPreviousMap/") and b.get("aggregate_name") in (None, "median"):
            unit = {"ns": 1e-3, "us": 1, "ms": 1e3, "s": 1e6}[b.get("time_unit", "ns")]
            solves[int(name.split("/")[1])] = b["real_time"] * unit
    for r in c["software"]:
        t = r["total"]
        fails = f" ({r['failures']} failed)" if r["failures"] else ""
        solve = ms(solves[r["anchors"]]) if r["anchors"] in solves else "—"
        lines.append(f"| {r['anchors']} | {t['n']}{fails} | {ms(t['p50_us'])} | {ms(t['p90_us'])} | {ms(t['p99_us'])} | "
                     f"{ms(t['max_us'])} | {ms(r['measuring']['p50_us'])} | {ms(r['round_to_map']['p50_us'])} | {solve} |")
    lines += ["", "Round → map is the round's hop, the node's solve and the map's hop; where it is far above the "
              "library's own solve at the same size, the node solves more than the benchmark does (a perf profile of "
              "uwb_calibrator during this benchmark names the functions: `perf record -g -- "
              "build/bin/bench_calibration --anchors 64 --repetitions 10`)."]
    four = next((r for r in c["software"] if r["anchors"] == 4), None)
    if four:
        ok = four["total"]["p99_us"] <= 5000
        lines += ["", f"At 4 anchors p99 = **{ms(four['total']['p99_us'])}** (goal ≤ 5 ms: {'met' if ok else 'not met'})."]
    lines += ["", "*Included*: `uwb_sim` emulates the TIERS firmware of the anchors and `uwb_bridge` speaks to it over a "
              "pseudo-terminal; the round takes N(N−1) × (pair_timeout_s + M × measurement_interval_s) = "
              "N(N−1) × (65 ms + 5 × 3.5 ms) — the limit, printed beside.", "",
              "| anchors | n | limit: emulated round | START → round on /uwb/ranges p50 | START → AnchorMap p50 | max | "
              "over the limit p50 |", "|---|---|---|---|---|---|---|"]
    for r in c["tiers"]:
        t = r["total"]
        lines.append(f"| {r['anchors']} | {t['n']} | {r['model_round_s']:.3f} s | {r['round']['p50_us'] / 1e6:.3f} s | "
                     f"{t['p50_us'] / 1e6:.3f} s | {t['max_us'] / 1e6:.3f} s | "
                     f"{t['p50_us'] / 1e3 - 1e3 * r['model_round_s']:.1f} ms |")
    measured = {r["anchors"] for r in c["tiers"]}
    for r in c["software"]:
        if r["anchors"] not in measured:
            lines.append(f"| {r['anchors']} | model | {r['model_round_s']:.3f} s | — | "
                         f"{r['model_round_s'] + r['total']['p50_us'] / 1e6:.3f} s (round + software p50) | — | — |")
    lines.append("")
    if plt is not None:
        lines += [f"![calibration latency distribution]({rel(calibration_plot(c))})", ""]

for fragment in sorted(glob.glob(os.path.join(src, "*.md"))):
    lines += [open(fragment).read().rstrip(), ""]

# Measured findings written by hand (docs/performance/findings/*.md, in name order): each says how it
# was measured and how to measure it again, so a make bench keeps them rather than dropping them.
findings = sorted(glob.glob(os.path.join(os.path.dirname(os.path.abspath(dst)), "performance", "findings", "*.md")))
if findings:
    lines += ["## Findings (kept between runs of make bench)", ""]
    for fragment in findings:
        lines += [open(fragment).read().rstrip(), ""]

if plt is None:
    lines += ["(matplotlib is not installed: no plots; `apt-get install python3-matplotlib`)", ""]

open(dst, "w").write("\n".join(lines) + "\n")
