#!/usr/bin/env python3
"""mutants.py - the mutation study's result (reference/suite/mutants.sh).

  mutants.py OUT WALL_S JOBS REVISION
      reads OUT/mutants.def, OUT/rc-<name> and OUT/run-<name>/conformance.json
      of every job and writes OUT/mutants.json (schema emaref-mutants/1).
      Exit 1 when a mutant is caught by no case or the unmutated model fails
      a case, 2 when a job could not be run.
  mutants.py --readme MUTANTS_JSON README
      regenerates the study's tables in README between the markers
      <!-- mutants:begin --> and <!-- mutants:end -->.

A case catches a mutant when a quantity of it fails (or is unusable) with
the mutant as candidate.  Per catching case: every failing quantity with its
margin (the worst item's |d| / limit) and "first", the quantity of the
largest margin: the one that would still catch a smaller mutation.
"""
import json
import os
import sys
import textwrap

SCHEMA = "emaref-mutants/1"
SHORT = {"samples": "s", "harmonics": "h", "harmonics_fft": "hF", "fc": "fc",
         "fc_fft": "fcF", "outcome": "o"}
BEGIN, END = "<!-- mutants:begin -->", "<!-- mutants:end -->"


def read_def(out):
    rows = []
    with open(os.path.join(out, "mutants.def")) as f:
        for line in f:
            name, kind, what, arg = line.rstrip("\n").split("|", 3)
            rows.append({"name": name, "kind": kind, "ingredient": what, "change": arg})
    return rows


def load_start(out):
    """the 1-minute load average when the study started (the machine is shared)"""
    try:
        return float(open(os.path.join(out, "load-start")).read())
    except (OSError, ValueError):
        return None


def caught_by(conf):
    """the cases of a conformance.json that fail, with their quantities"""
    res = []
    for c in conf["cases"]:
        if c["status"] not in ("fail", "error"):
            continue
        qs = [{"name": q["name"], "status": q["status"], "margin": q.get("margin"),
               "where": q["where"]}
              for q in c["quantities"] if q["status"] in ("fail", "error")]
        def key(q):
            m = q["margin"]
            return -1.0 if m is None else m
        first = max(qs, key=key)
        res.append({"case": c["id"], "first": first["name"], "margin": first["margin"],
                    "quantities": qs})
    return res


def study(out, wall, jobs, revision):
    rows = read_def(out)
    doc = {"schema": SCHEMA, "command": "make conformance-mutants "
           "(reference/suite/mutants.sh)", "revision": revision,
           "wall_time_s": wall, "jobs": jobs, "cpus": os.cpu_count(),
           "load_average": {"start": load_start(out), "end": round(os.getloadavg()[0], 2)},
           "mutant_solver": {"method": os.environ.get("MUTANT_SOLVER", ""),
                             "rtol": float(os.environ.get("MUTANT_RTOL", "nan"))},
           "unmutated": [], "mutants": []}
    status = 0
    cases = None
    for r in rows:
        rcf = os.path.join(out, "rc-" + r["name"])
        err = os.path.join(out, "error-" + r["name"])
        if not os.path.exists(rcf) and not os.path.exists(err):
            continue                        # not asked for (MUTANT_NAMES)
        if os.path.exists(err):
            print(open(err).read().strip(), file=sys.stderr)
            status = 2
            continue
        rc, secs, solver, rtol = open(rcf).read().split()
        cj = os.path.join(out, "run-" + r["name"], "conformance.json")
        if rc not in ("0", "1") or not os.path.exists(cj):
            print("mutants: %s: the conformance run failed (exit %s; %s)"
                  % (r["name"], rc, os.path.join(out, "run-" + r["name"] + ".log")),
                  file=sys.stderr)
            status = 2
            continue
        conf = json.load(open(cj))
        if cases is None:
            cases = [c["id"] for c in conf["cases"]]
        by = caught_by(conf)
        entry = {"name": r["name"], "kind": r["kind"], "ingredient": r["ingredient"],
                 "change": r["change"], "solver": {"method": solver, "rtol": float(rtol)},
                 "wall_time_s": int(secs), "cases": len(conf["cases"])}
        if r["kind"] in ("none", "check"):
            entry["passed"] = conf["summary"]["passed"]
            entry["min_digits"] = conf["summary"]["min_digits"]
            entry["failing"] = by
            doc["unmutated"].append(entry)
            if rc != "0":
                print("mutants: the unmutated model (%s %s) fails: %s"
                      % (solver, rtol, ", ".join(b["case"] + " " + b["first"] for b in by)),
                      file=sys.stderr)
                status = max(status, 1)
            print("mutants: %s (%s %s): passes %d of %d" % (r["name"], solver, rtol,
                  entry["passed"], entry["cases"]))
        else:
            entry["caught_by"] = by
            doc["mutants"].append(entry)
            if not by:
                print("mutants: %s is caught by no case" % r["name"], file=sys.stderr)
                status = max(status, 1)
            print("mutants: %s: caught by %d of %d (%s)" % (r["name"], len(by),
                  len(conf["cases"]), ", ".join(b["case"] + " " + SHORT[b["first"]]
                                                for b in by) or "none"))
    doc["cases"] = cases or []
    # the case files and references the study was made on (the runner notes
    # a case or reference changed since: the study is then to be made again)
    man = os.path.join(os.environ.get("MUTANT_SUITE", ""), "manifest.json")
    if os.path.exists(man):
        mc = [c for c in json.load(open(man))["cases"] if c["id"] in doc["cases"]]
        doc["case_sha256"] = {c["id"]: c.get("case_sha256") for c in mc}
        doc["reference_sha256"] = {c["id"]: c.get("reference_sha256") for c in mc}
    doc["all_caught"] = bool(doc["mutants"]) and all(m["caught_by"] for m in doc["mutants"])
    doc["unmutated_passes"] = bool(doc["unmutated"]) and all(
        u["passed"] == u["cases"] for u in doc["unmutated"])
    with open(os.path.join(out, "mutants.json"), "w") as f:
        json.dump(doc, f, indent=2)
        f.write("\n")
    return status


def readme(path_json, path_md):
    doc = json.load(open(path_json))
    cases, muts = doc["cases"], doc["mutants"]
    n = len(cases)
    P = []                                  # the prose, wrapped at the end
    L = []
    sol = doc["mutant_solver"]
    unm = "; ".join("with %s at rtol %g it passes %d of %d cases"
                    % (u["solver"]["method"], u["solver"]["rtol"], u["passed"], u["cases"])
                    for u in doc["unmutated"])
    P.append("Generated by `%s` at revision %s: %d mutants through the %d cases, candidate"
             % (doc["command"].split(" (")[0], doc["revision"], len(muts), n))
    la = doc.get("load_average", {})
    load = ""
    if la.get("start") is not None:
        load = " (on %d cores, load average %.1f at the start, %.1f at the end)" % (
            doc.get("cpus") or 0, la["start"], la["end"])
    P.append("%s at rtol %g, %d jobs: %d s wall%s." % (sol["method"], sol["rtol"],
             doc["jobs"], doc["wall_time_s"], load))
    P.append("%s caught by at least one case."
             % ("Every mutant is" if doc["all_caught"] else "**Not every mutant is**"))
    P.append("The unmutated model: %s." % unm)
    L.extend(textwrap.wrap(" ".join(P), 96))
    L.append("")
    L.append("| # | mutant | kind | ingredient |")
    L.append("|---|---|---|---|")
    for i, m in enumerate(muts, 1):
        L.append("| %d | %s | %s | %s |" % (i, m["name"], m["kind"], m["ingredient"]))
    L.append("")
    L.append("| # | mutant | caught by | first (cases) | failing (cases) |")
    L.append("|---|---|---|---|---|")
    for i, m in enumerate(muts, 1):
        firsts, fails = {}, {}
        for b in m["caught_by"]:
            firsts[b["first"]] = firsts.get(b["first"], 0) + 1
            for q in b["quantities"]:
                fails[q["name"]] = fails.get(q["name"], 0) + 1
        fq = ", ".join("%s %d" % (SHORT[q], k) for q, k in
                       sorted(firsts.items(), key=lambda x: -x[1])) or "-"
        fl = ", ".join("%s %d" % (SHORT[q], fails[q]) for q in SHORT if q in fails) or "-"
        L.append("| %d | %s | %d of %d | %s | %s |"
                 % (i, m["name"], len(m["caught_by"]), n, fq, fl))
    L.append("")
    L.extend(textwrap.wrap(
        "First: the failing quantity of the largest margin |d| / limit in that case (the one "
        "that would still catch a smaller mutation); failing: in how many cases each quantity "
        "fails (s samples, h exact harmonics, hF FFT-peak harmonics, fc, fcF their FC, o the "
        "outcome; a quantity not listed fails in none).", 96))
    L.append("")
    L.extend(textwrap.wrap(
        "Per case (row) and mutant (column, numbered as above): the quantity that catches it "
        "first, `.` not caught. `mutants.json` has every failing quantity and its margin; the "
        "runner names these ingredients beside a failing case.", 96))
    L.append("")
    L.append("| case | " + " | ".join(str(i) for i in range(1, len(muts) + 1)) + " |")
    L.append("|---|" + "---|" * len(muts))
    for c in cases:
        cells = []
        for m in muts:
            b = [x for x in m["caught_by"] if x["case"] == c]
            cells.append(SHORT[b[0]["first"]] if b else ".")
        L.append("| %s | %s |" % (c, " | ".join(cells)))
    text = open(path_md).read()
    i, j = text.find(BEGIN), text.find(END)
    if i < 0 or j < i:
        print("mutants: %s has no %s ... %s markers" % (path_md, BEGIN, END), file=sys.stderr)
        return 2
    text = text[:i + len(BEGIN)] + "\n" + "\n".join(L) + "\n" + text[j:]
    tmp = path_md + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path_md)
    return 0


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "--readme":
        sys.exit(readme(sys.argv[2], sys.argv[3]))
    if len(sys.argv) != 5:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(study(sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]))
