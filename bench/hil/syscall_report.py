#!/usr/bin/python3
"""System calls per cycle of a process, every thread counted (scripts/bench-syscalls).

Reads `strace -f -ff -o PREFIX` outputs (one file PREFIX.TID per thread) of two runs of one
process that differ only in length (a short and a long run), and prints, per process, the calls
per cycle by name: (calls of the long run - calls of the short run) / (cycles long - cycles short),
so that start-up and shut-down (DDS discovery, file opening, ...) cancel out exactly.

  syscall_report.py --json OUT.json --md OUT.md NAME:SHORT_DIR:SHORT_CYCLES:LONG_DIR:LONG_CYCLES ...

Each DIR holds the strace files (trace.TID). Thread names come from prctl(PR_SET_NAME) and from
writes to /proc/self/task/TID/comm (pthread_setname_np) seen in the traces; a thread with no
name is "tid". Columns of the table: total, then the calls the issue tracks by name, then the rest.
"""
import argparse
import collections
import glob
import json
import os
import re
import sys

CALL = re.compile(r"^(?:\d+\s+)?(?:[\d:.]+\s+)?([a-z_0-9]+)\(")
SETNAME = re.compile(r'prctl\(PR_SET_NAME, "([^"]*)"')
COMM_OPEN = re.compile(r'open(?:at)?\(.*"/proc/self/task/(\d+)/comm".*\)\s*=\s*(\d+)')
COMM_WRITE = re.compile(r'^write\((\d+), "([^"]*)"')
TRACKED = ["clock_gettime", "clock_nanosleep", "recvmsg", "recvmmsg", "sendto", "sendmmsg",
           "write", "read", "rt_sigtimedwait", "ppoll", "poll", "futex", "epoll_wait", "select"]


def read_run(directory):
    """{tid: Counter(name -> calls)}, {tid: thread name}"""
    calls = {}
    names = {}
    for path in glob.glob(os.path.join(directory, "trace.*")):
        tid = int(path.rsplit(".", 1)[1])
        c = collections.Counter()
        comm_fd = {}
        with open(path, errors="replace") as f:
            for line in f:
                if line.startswith("+++") or line.startswith("---"):
                    continue
                m = CALL.match(line)
                if not m:
                    continue
                c[m.group(1)] += 1
                s = SETNAME.search(line)
                if s:
                    names[tid] = s.group(1)
                o = COMM_OPEN.search(line)
                if o:
                    comm_fd[o.group(2)] = int(o.group(1))
                w = COMM_WRITE.match(line)
                if w and w.group(1) in comm_fd:
                    names[comm_fd.pop(w.group(1))] = w.group(2).rstrip("\\n")
        calls[tid] = c
    return calls, names


def thread_key(tid, names, main_tid):
    if tid == main_tid:
        return "main"
    return names.get(tid, "tid")


def per_name(calls, names):
    """Counter per thread name (threads of one name summed), and the process total."""
    main_tid = min(calls) if calls else -1
    by_thread = collections.defaultdict(collections.Counter)
    for tid, c in calls.items():
        by_thread[thread_key(tid, names, main_tid)].update(c)
    total = collections.Counter()
    for c in by_thread.values():
        total.update(c)
    return by_thread, total


def per_cycle(long_c, short_c, cycles):
    out = {}
    for k in set(long_c) | set(short_c):
        v = (long_c.get(k, 0) - short_c.get(k, 0)) / cycles
        if abs(v) >= 0.005:
            out[k] = round(v, 3)
    return dict(sorted(out.items(), key=lambda kv: -kv[1]))


def analyse(spec):
    name, short_dir, short_cycles, long_dir, long_cycles = spec.split(":")
    cycles = int(long_cycles) - int(short_cycles)
    if cycles <= 0:
        raise SystemExit(f"{name}: the long run ({long_cycles} cycles) is not longer than the "
                         f"short one ({short_cycles})")
    sc, sn = read_run(short_dir)
    lc, ln = read_run(long_dir)
    if not sc or not lc:
        raise SystemExit(f"{name}: no strace output in {short_dir if not sc else long_dir}")
    s_threads, s_total = per_name(sc, sn)
    l_threads, l_total = per_name(lc, ln)
    total = per_cycle(l_total, s_total, cycles)
    threads = {}
    for t in sorted(set(s_threads) | set(l_threads)):
        pc = per_cycle(l_threads.get(t, {}), s_threads.get(t, {}), cycles)
        if pc:
            threads[t] = {"total": round(sum(pc.values()), 3), "calls": pc}
    return {"process": name, "cycles": cycles, "short_cycles": int(short_cycles),
            "long_cycles": int(long_cycles), "threads_long_run": len(lc),
            "total": round(sum(total.values()), 3), "calls": total, "per_thread": threads}


def markdown(results):
    cols = [c for c in TRACKED if any(c in r["calls"] for r in results)]
    head = "| process | system calls per cycle | " + " | ".join(cols) + " | other |"
    lines = [head, "|" + "---|" * (len(cols) + 3)]
    for r in results:
        other = r["total"] - sum(r["calls"].get(c, 0) for c in cols)
        cells = [f'{r["calls"].get(c, 0):.2f}' for c in cols]
        lines.append(f'| {r["process"]} | {r["total"]:.2f} | ' + " | ".join(cells) +
                     f" | {other:.2f} |")
    lines.append("")
    lines.append("Per thread (calls per cycle; threads of one name summed):")
    lines.append("")
    for r in results:
        parts = []
        for t, v in r["per_thread"].items():
            top = ", ".join(f"{k} {n:.2f}" for k, n in list(v["calls"].items())[:4])
            parts.append(f'{t} {v["total"]:.2f} ({top})')
        lines.append(f'- {r["process"]} ({r["cycles"]} cycles): ' + "; ".join(parts))
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--json")
    ap.add_argument("--md")
    ap.add_argument("runs", nargs="+", metavar="NAME:SHORT_DIR:SHORT_CYCLES:LONG_DIR:LONG_CYCLES")
    a = ap.parse_args()
    results = [analyse(s) for s in a.runs]
    md = markdown(results)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(results, f, indent=1)
    if a.md:
        with open(a.md, "w") as f:
            f.write(md)
    sys.stdout.write(md)


if __name__ == "__main__":
    main()
