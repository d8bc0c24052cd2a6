#!/usr/bin/env python3
"""Runs a command and prints the peak of the summed resident memory of it and
all its descendants (sampled every 20 ms from /proc), in MB, on the last line:
    python3 scripts/bench/tree_peak_rss.py CMD [ARGS...]
The command's own output goes to its stdout and stderr as usual; the exit code is its."""
import os, subprocess, sys, time


def tree_rss_kb(root):
    children = {}
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open(f"/proc/{pid}/stat") as f:
                ppid = int(f.read().rsplit(")", 1)[1].split()[1])
        except (OSError, IndexError, ValueError):
            continue
        children.setdefault(ppid, []).append(int(pid))
    total, todo = 0, [root]
    while todo:
        pid = todo.pop()
        todo += children.get(pid, [])
        try:
            with open(f"/proc/{pid}/status") as f:
                for line in f:
                    if line.startswith("VmRSS:"):
                        total += int(line.split()[1])
        except OSError:
            pass
    return total


proc = subprocess.Popen(sys.argv[1:])
peak = 0
while proc.poll() is None:
    peak = max(peak, tree_rss_kb(proc.pid))
    time.sleep(0.02)
print(f"peak resident memory of the whole run: {peak / 1024:.0f} MB")
sys.exit(proc.returncode)
