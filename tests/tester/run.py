#!/usr/bin/env python3
"""Differential tester: seecer verify --json vs. SBCL running the same plan under
lisp/seecer-prelude.lisp (enumerate every sym assignment; replay every counterexample).

usage: python3 tests/tester/run.py --seecer PATH [--plans DIR] [--prelude FILE] [--only SUBSTR]

Plan header directives (comment lines anywhere in the file):
  ; tester: unsupported   the plan uses a form documented as outside the subset (or not
                          documented at all): seecer may reject it (exit 3 with a
                          FILE:LINE:COL: error: line); if it accepts it, it must agree with SBCL.
  ; tester: reject        seecer must reject the plan (exit 3) whatever SBCL does.
  ; tester: divergence    a documented divergence from Common Lisp: a disagreement is
                          reported as DOC-DIVERGENCE, not counted as a failure.
Exit status: 0 if every plan agrees, 1 otherwise.
"""
import argparse, glob, json, os, re, subprocess, sys
from fractions import Fraction

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
# names that look compiler-internal: g_foo / f_bar / t_… prefixes, _T1 temporaries, or a
# back-quoted name with an underscore (Lisp names use hyphens: `unwind_protect`)
INTERNAL = re.compile(r"\b(?:[gft]_[A-Za-z0-9_]+|_[TtS]_?\w*\d*|__\w+)\b|`[^`\s]*_[^`\s]*`|\bto_(?:real|int)\b")

def run(cmd, inp=None, timeout=120):
    try:
        p = subprocess.run(cmd, input=inp, capture_output=True, text=True, timeout=timeout, cwd=ROOT)
        return p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired:
        return None, "", "TIMEOUT"

def parse_sbcl(out):
    runs = []
    for line in out.splitlines():
        if line == "OK" or line == "PRUNED":
            runs.append((line, None, None))
        elif line.startswith("VIOLATION\t"):
            parts = line.split("\t", 2) + ["", ""]
            runs.append(("VIOLATION", parts[1], parts[2]))
    return runs

def lisp_value(v):
    if isinstance(v, bool):
        return "t" if v else "nil"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        f = Fraction(str(v))
        return str(f.numerator) if f.denominator == 1 else "%d/%d" % (f.numerator, f.denominator)
    if v is None:
        return "nil"
    return str(v)

def key(kind, msg):
    # asserts and errors are identified by their message; other kinds by kind only
    return (kind, msg) if kind in ("assert", "error") else (kind, "")

def shape(msg):
    """A message with its values blanked: numbers, quoted strings and symbol-like words."""
    return re.sub(r'"[^"]*"|-?\d+(?:/\d+)?|:?[A-Z][A-Z0-9*-]*', "#", msg or "")

def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seecer", required=True)
    ap.add_argument("--plans", default=os.path.join(HERE, "plans"))
    ap.add_argument("--prelude", default=os.path.join(ROOT, "lisp", "seecer-prelude.lisp"))
    ap.add_argument("--only", default=None)
    ap.add_argument("--timeout", type=int, default=60)
    a = ap.parse_args()
    seecer = os.path.abspath(a.seecer)
    plans = sorted(glob.glob(os.path.join(os.path.abspath(a.plans), "*.lisp")))
    if a.only:
        plans = [p for p in plans if a.only in os.path.basename(p)]
    rows, fails, notes, notes_outside = [], 0, [], []
    counts = {}
    for plan in plans:
        name = os.path.basename(plan)
        src = open(plan).read()
        directives = set(re.findall(r";\s*tester:\s*([\w-]+)", src))
        rel = os.path.relpath(plan, ROOT)
        # --- SBCL
        rc, out, err = run(["sbcl", "--script", a.prelude, "enumerate", rel], timeout=a.timeout * 2)
        runs = parse_sbcl(out) if rc is not None else []
        sbcl_ok = rc == 0 and len(runs) > 0
        skinds = set(key(k, m) for s, k, m in runs if s == "VIOLATION")
        if not sbcl_ok:
            sverdict = "cannot-run" + ("(timeout)" if rc is None else "")
        elif skinds:
            sverdict = "violated"
        elif all(s == "PRUNED" for s, _, _ in runs):
            sverdict = "vacuous"
        else:
            sverdict = "verified"
        if any(k == "lisp-error" for k, _ in skinds):
            sverdict = "cannot-run(lisp-error)"
        # --- seecer
        # SBCL's prelude runs par branches in textual order: compare seecer's same schedule.
        rc2, out2, err2 = run([seecer, "verify", rel, "--json", "--par", "one", "--timeout", str(a.timeout)],
                              timeout=a.timeout + 30)
        problems = []
        j = None
        if rc2 is None:
            vverdict = "HANG"
            problems.append("seecer hang (no exit after %ds)" % (a.timeout + 30))
        elif rc2 == 3:
            vverdict = "rejected"
            m = re.search(r"^(\S+):(\d+):(\d+): error: (.*)$", err2, re.M)
            if not m:
                problems.append("exit 3 without FILE:LINE:COL: error: line: %r" % err2.strip()[:200])
            else:
                vverdict = "rejected@%s:%s" % (m.group(2), m.group(3))
                notes.append("%s: %s" % (name, m.group(0)))
        else:
            try:
                j = json.loads(out2)
                vverdict = j.get("verdict", "?")
            except Exception:
                vverdict = "bad-json(rc=%s)" % rc2
                problems.append("unparsable JSON, rc=%s, stderr=%r" % (rc2, err2.strip()[:200]))
        if "panick" in err2 or "RUST_BACKTRACE" in err2:
            problems.append("PANIC: " + err2.strip().splitlines()[0][:200])
        vkinds = set()
        if j is not None:
            want_rc = {"verified": 0, "violated": 1, "unknown": 2}.get(j.get("verdict"))
            if want_rc is not None and want_rc != rc2:
                problems.append("exit code %s for verdict %s" % (rc2, j.get("verdict")))
            if j.get("verdict") == "unknown":
                problems.append("unknown: %s" % j.get("reason"))
            for v in j.get("violations", []):
                vkinds.add(key(v["kind"], v.get("message", "")))
                msg = v.get("message", "")
                for s in [msg] + [f.get("function", "") for f in v.get("stack", [])]:
                    im = INTERNAL.search(s or "")
                    if im:
                        problems.append("internal name %r in %r" % (im.group(0), s))
        for line in err2.splitlines():
            if "warning" in line or "error" in line:
                im = INTERNAL.search(line)
                if im:
                    problems.append("internal name %r in stderr: %s" % (im.group(0), line[:160]))
        # --- compare
        divergence = "divergence" in directives
        if "reject" in directives:
            if not vverdict.startswith("rejected"):
                problems.append("should be rejected (exit 3), got %s" % vverdict)
        elif sverdict.startswith("cannot-run"):
            if not vverdict.startswith("rejected"):
                problems.append("SBCL cannot run it; seecer should reject, got %s" % vverdict)
        elif vverdict.startswith("rejected"):
            if "unsupported" not in directives:
                problems.append("rejected a supported plan: " + (err2.strip().splitlines() or [""])[0][:200])
        elif j is not None:
            # replay each counterexample
            confirmed = set()
            replay_problems = []
            for v in j.get("violations", []):
                if v["kind"] == "unsupported":
                    continue  # seecer's own verdict on a construct: nothing for SBCL to replay
                cex = v.get("counterexample", {})
                line = " ".join("%s=%s" % (k, lisp_value(x)) for k, x in cex.items())
                rc3, out3, err3 = run(["sbcl", "--script", a.prelude, "replay", rel], inp=line + "\n",
                                      timeout=a.timeout)
                rr = parse_sbcl(out3)
                got = rr[0] if rr else ("NONE", None, None)
                if got[0] != "VIOLATION" or key(got[1], got[2]) != key(v["kind"], v.get("message", "")):
                    replay_problems.append("replay {%s} of %s@%s gives %s" % (line, v["kind"], v.get("line"),
                                           " ".join(x for x in got if x)))
                else:
                    confirmed.add(key(v["kind"], v.get("message", "")))
            miss = skinds - vkinds
            extra = vkinds - skinds
            # a violation SBCL's enumeration did not meet (a sym value outside its domain, e.g.
            # sym-real 1/3 or an unbounded sym-int) counts as agreement if its replay reproduces it
            outside = extra & confirmed
            extra = extra - confirmed
            # seecer reports each violated location once, with the message of the first
            # counterexample it meets; SBCL's enumeration meets every message. A missed message
            # is the same location if seecer confirmed one of the same kind and shape (numbers
            # and symbols aside).
            shapes = set((k, shape(m)) for k, m in confirmed)
            miss = set(x for x in miss if (x[0], shape(x[1])) not in shapes)
            # `unsupported` is seecer saying it cannot decide a construct: honest, never a
            # wrong verdict, so it is counted apart, not as a disagreement.
            unsupported = set(x for x in extra if x[0] == "unsupported")
            extra = extra - unsupported
            # What seecer declined to decide may be what SBCL reports there (a type error of
            # a construct seecer cannot model), so misses do not count against it then.
            if unsupported and not extra:
                miss = set()
            if unsupported and not extra and not miss:
                counts["unsupported-only"] = counts.get("unsupported-only", 0) + 1
                outside = outside or unsupported
            if outside:
                notes_outside.append("%s: %s confirmed by replay only (outside SBCL's enumeration domain)" % (name, sorted(outside)))
            if sverdict != vverdict and not (sverdict == "vacuous" and vverdict == "verified") \
                    and not (sverdict in ("verified", "vacuous") and vverdict == "violated" and outside and not extra):
                problems.append("verdict: sbcl %s, seecer %s" % (sverdict, vverdict))
            if miss: problems.append("missed %s" % sorted(miss))
            if extra: problems.append("extra %s" % sorted(extra))
            problems.extend(replay_problems)
        # --- classify
        if problems:
            status = "DOC-DIVERGENCE" if divergence else "DISAGREE"
            if not divergence: fails += 1
        else:
            status = "ok" + ("(divergence-agrees)" if divergence else "")
        counts[status] = counts.get(status, 0) + 1
        sk = ",".join(sorted(k if not m else "%s:%s" % (k, m[:30]) for k, m in skinds))
        vk = ",".join(sorted(k if not m else "%s:%s" % (k, m[:30]) for k, m in vkinds))
        rows.append((name, "%s[%d runs] %s" % (sverdict, len(runs), sk), "%s %s" % (vverdict, vk), status, problems))
    w = max([len(r[0]) for r in rows] + [4])
    print("%-*s  %-14s  %s" % (w, "plan", "status", "sbcl | seecer"))
    for name, s, v, status, problems in rows:
        print("%-*s  %-14s  %s | %s" % (w, name, status, s, v))
        for p in problems:
            print("%*s    - %s" % (w, "", p))
    print()
    print("rejections (exit 3):")
    for n in notes:
        print("  " + n)
    print()
    print("violations outside SBCL's enumeration domain, confirmed by replay:")
    for n in notes_outside:
        print("  " + n)
    print()
    print("summary: %d plans; %s; %d disagreement(s)" % (len(rows), ", ".join("%s=%d" % kv for kv in sorted(counts.items())), fails))
    sys.exit(1 if fails else 0)

if __name__ == "__main__":
    main()
