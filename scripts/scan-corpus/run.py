#!/usr/bin/env python3
"""Runs sherd on every scan of tests/corpus/corpus.json and tabulates what came out.

    python3 scripts/scan-corpus/run.py [--small] [--only a,b] [--check] [--timeout 600]
                                       [--sherd PATH] [--work DIR]

For each scan: collect.py puts it in WORK/scans/, a puzzle.json with sherd's defaults plus
the entry's "puzzle" fields goes to WORK/cases/NAME/, `sherd build` runs under a time limit
(its process group is killed at the limit), then check_stls.py checks WORK/out/NAME. One
scan's failure never stops the others. Writes WORK/table.md and WORK/table.json.

--check: exit 1 unless every scan run meets its corpus "expect": "puzzle" = exit 0, verify
PASS and check_stls.py passes; "error" = a non-zero exit within 10 s with a one-line message
(a line starting "sherd:" or "error", at most 300 characters).
"""
import argparse
import datetime
import hashlib
import json
import os
import shutil
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
ERROR_SECONDS = 10
ERROR_MAX_CHARS = 300


def run_limited(cmd, log_path, timeout, cwd):
    t0 = time.monotonic()
    with open(log_path, "wb") as log:
        try:
            p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, cwd=cwd, start_new_session=True)
        except OSError as e:  # e.g. the binary is being relinked
            log.write(("scan-corpus: error: cannot start %s: %s\n" % (cmd[0], e)).encode())
            return 127, time.monotonic() - t0
        try:
            rc = p.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            try:
                os.killpg(p.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            p.wait()
            rc = 124
    return rc, time.monotonic() - t0


def wait_for(path, seconds=300):
    """The binary may be relinked under us by a concurrent build: wait until it is back."""
    t0 = time.monotonic()
    while not os.access(path, os.X_OK) and time.monotonic() - t0 < seconds:
        time.sleep(2)


def snapshot(sherd, work):
    """Copies sherd and its OpenVDB module to WORK/bin so that one run uses one binary even
    while a concurrent build relinks build/src/app/sherd. Returns (path, identity)."""
    bindir = os.path.join(work, "bin")
    os.makedirs(bindir, exist_ok=True)
    here = os.path.dirname(sherd)
    vdb = [c for c in (os.environ.get("SHERD_VDB_MODULE", ""), os.path.join(here, "libsherd_vdb.so"),
                       os.path.join(here, "..", "sherd", "shell", "libsherd_vdb.so")) if c and os.path.exists(c)]
    copy = os.path.join(bindir, "sherd")
    for attempt in range(30):
        wait_for(sherd)
        try:
            shutil.copy2(sherd, copy)
            if vdb:
                shutil.copy2(vdb[0], os.path.join(bindir, "libsherd_vdb.so"))
            version = subprocess.run([copy, "--version"], capture_output=True, text=True, timeout=30)
            if version.returncode == 0:
                break
        except (OSError, subprocess.SubprocessError):
            pass
        time.sleep(10)
    else:
        return sherd, {"binary": sherd, "note": "could not snapshot; ran the binary in place"}
    if vdb:
        os.environ["SHERD_VDB_MODULE"] = os.path.join(bindir, "libsherd_vdb.so")
    with open(copy, "rb") as f:
        digest = hashlib.sha256(f.read()).hexdigest()[:12]
    git = subprocess.run(["git", "-C", ROOT, "describe", "--always", "--dirty"], capture_output=True, text=True)
    ident = {"binary": sherd, "version": version.stdout.strip(), "sha256": digest,
             "built": datetime.datetime.fromtimestamp(os.path.getmtime(sherd)).isoformat(timespec="seconds"),
             "tree": git.stdout.strip(), "run": datetime.datetime.now().isoformat(timespec="seconds")}
    return copy, ident


def error_line(log_text):
    for line in log_text.splitlines():
        s = line.strip()
        if s.startswith("sherd:") or s.lower().startswith("error"):
            return s
    return ""


def verify_reason(log_text):
    """When sherd printed no error line but verify failed: its first failing piece, and how many."""
    bad = [l.strip() for l in log_text.splitlines()
           if l.startswith("verify: ") and not l.rstrip().endswith(" ok") and not l.startswith("verify: PASS")
           and not l.startswith("verify: FAIL")]
    if not bad:
        return ""
    first = " ".join(bad[0].split())
    return "%s%s" % (first, " (+%d more)" % (len(bad) - 1) if len(bad) > 1 else "")


def verify_result(log_text):
    if "verify: PASS" in log_text:
        return "PASS"
    if "verify: FAIL" in log_text:
        return "FAIL"
    return "-"


def deep_merge(a, b):
    out = dict(a)
    for k, v in b.items():
        out[k] = deep_merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--small", action="store_true")
    ap.add_argument("--only", default="")
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--timeout", type=float, default=600)
    ap.add_argument("--sherd", default=os.path.join(ROOT, "build", "src", "app", "sherd"))
    ap.add_argument("--work", default=os.path.join(ROOT, "build", "scan-corpus"))
    ap.add_argument("--corpus", default=os.path.join(ROOT, "tests", "corpus", "corpus.json"))
    ap.add_argument("--in-place", action="store_true", help="run --sherd itself, not a snapshot copy of it")
    a = ap.parse_args()
    work = os.path.abspath(a.work)
    sherd = os.path.abspath(a.sherd)
    if not os.access(sherd, os.X_OK):
        print("scan-corpus: %s is missing: run make build" % sherd, file=sys.stderr)
        return 2
    with open(a.corpus) as f:
        corpus = json.load(f)
    scans = [e for e in corpus["scans"] if (not a.small or e.get("small"))
             and (not a.only or e["name"] in a.only.split(","))]
    if not scans:
        print("scan-corpus: no scan selected", file=sys.stderr)
        return 2
    collect = [sys.executable, os.path.join(HERE, "collect.py"), "--out", work,
               "--only", ",".join(e["name"] for e in scans), "--corpus", a.corpus]
    if subprocess.call(collect) != 0:
        print("scan-corpus: collect.py failed", file=sys.stderr)
        return 2
    if not a.in_place:
        sherd, ident = snapshot(sherd, work)
    else:
        ident = {"binary": sherd}
    print("scan-corpus: sherd %s" % json.dumps(ident), flush=True)
    with open(os.path.join(work, "scans", "index.json")) as f:
        index = json.load(f)
    results = []
    for e in scans:
        name = e["name"]
        case = os.path.join(work, "cases", name)
        out = os.path.join(work, "out", name)
        os.makedirs(case, exist_ok=True)
        subprocess.call(["rm", "-rf", out])
        # The defaults, with the pull-off check failing a piece that cannot be put on its core:
        # the corpus counts puzzles that can be assembled.
        cfg = deep_merge({"name": name, "input": os.path.join(work, "scans", index[name]["file"]), "output": out,
                          "verify": {"pull_off": True}},
                         e.get("puzzle", {}))
        with open(os.path.join(case, "puzzle.json"), "w") as f:
            json.dump(cfg, f, indent=2)
        print("scan-corpus: %s: sherd build (%d triangles, limit %g s)" % (name, index[name]["triangles"], a.timeout),
              flush=True)
        rc, secs = run_limited([sherd, "build", os.path.join(case, "puzzle.json")], os.path.join(case, "build.log"),
                               a.timeout, case)
        with open(os.path.join(case, "build.log"), encoding="utf-8", errors="replace") as f:
            log = f.read()
        err = error_line(log)
        if rc == 124 and not err:
            err = "timed out after %g s (scan-corpus limit)" % a.timeout
        row = {"scan": name, "classes": e.get("classes", []), "triangles": index[name]["triangles"],
               "expect": e.get("expect", "puzzle"), "small": bool(e.get("small")), "exit": rc,
               "verify": verify_result(log), "error": err[:200], "error_chars": len(err),
               "verify_reason": "" if err else verify_reason(log)[:200],
               "seconds": round(secs, 1), "pieces_ok": None, "pieces": None, "check": "-", "check_problems": []}
        if os.path.isdir(os.path.join(out, "stl")):
            cj = os.path.join(case, "check.json")
            with open(os.path.join(case, "check.txt"), "w") as ct:
                crc = subprocess.call([sys.executable, os.path.join(HERE, "check_stls.py"), out, "--json", cj],
                                      stdout=ct, stderr=subprocess.STDOUT)
            if os.path.exists(cj):
                with open(cj) as f:
                    c = json.load(f)
                row["pieces_ok"], row["pieces"] = c["pieces_ok"], c["pieces"]
                row["check_problems"] = c["problems"] + ["note: " + n for n in c["notes"]]
            row["check"] = "PASS" if crc == 0 else "FAIL"
        if row["expect"] == "error":
            row["met"] = (rc not in (0, 124) and secs < ERROR_SECONDS and bool(err) and len(err) <= ERROR_MAX_CHARS)
        else:
            row["met"] = rc == 0 and row["verify"] == "PASS" and row["check"] == "PASS"
        results.append(row)
        print("scan-corpus: %s: exit %d, verify %s, check %s, %s s%s" % (
            name, rc, row["verify"], row["check"], row["seconds"], (": " + err[:200]) if err else ""), flush=True)
        write_tables(work, results, ident)
    met = sum(1 for r in results if r["met"])
    print("scan-corpus: %d of %d scans as expected; table: %s" % (met, len(results), os.path.join(work, "table.md")))
    with open(os.path.join(work, "table.md")) as f:
        print(f.read())
    if a.check and met != len(results):
        for r in results:
            if not r["met"]:
                why = r["error"] or r["verify_reason"] or "; ".join(r["check_problems"][:3]) or ("verify " + r["verify"])
                print("scan-corpus: NOT AS EXPECTED (%s): %s: %s" % (r["expect"], r["scan"], why[:300]))
        return 1
    return 0


def write_tables(work, results, ident):
    with open(os.path.join(work, "table.json"), "w") as f:
        json.dump({"sherd": ident, "scans": results}, f, indent=1)
    lines = ["sherd: %s" % ", ".join("%s %s" % (k, v) for k, v in ident.items() if k != "binary"), "","| scan | class | triangles | expect | exit | verify | check_stls | pieces passing | time s | as expected | sherd's error, or verify's first failing piece |",
             "|---|---|---:|---|---:|---|---|---:|---:|---|---|"]
    for r in results:
        pieces = "-" if r["pieces"] is None else "%d / %d" % (r["pieces_ok"], r["pieces"])
        err = (r["error"] or r["verify_reason"]).replace("|", "\\|")
        lines.append("| %s | %s | %d | %s | %d | %s | %s | %s | %.1f | %s | %s |" % (
            r["scan"], ", ".join(r["classes"]), r["triangles"], r["expect"], r["exit"], r["verify"], r["check"], pieces,
            r["seconds"], "yes" if r["met"] else "**no**", err))
    met = sum(1 for r in results if r["met"])
    lines.append("")
    lines.append("%d of %d scans as expected." % (met, len(results)))
    with open(os.path.join(work, "table.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    sys.exit(main())
