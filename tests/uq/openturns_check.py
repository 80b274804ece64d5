#!/usr/bin/python3
"""Peer check of emaref's Sobol estimators against OpenTURNS (issue 13).

usage: openturns_check.py DESIGN.csv UQ.json QUANTITY [QUANTITY...]
       openturns_check.py --ishigami DUMP.json

The same rows are fed to both: emaref's Saltelli design (A, B, E_1..E_k,
the layout of OpenTURNS' SobolIndicesExperiment) and the model outputs on
them.  OpenTURNS computes first-order and total indices with its
Saltelli and Jansen estimators and their bootstrap intervals; each
emaref index must agree with each OpenTURNS estimate within the two
bootstrap intervals (the OpenTURNS estimate inside emaref's interval, or
emaref's inside OpenTURNS', widened by 0.01 for the interval's own
sampling error).  Exit 0 when all agree, 1 otherwise, 2 on bad input.
Morris: OpenTURNS 1.20 as packaged by Debian has no Morris method (the
otmorris module is not packaged), so Morris is checked against its
analytic values in tests/test_gsa.c instead.
"""
import csv
import json
import sys

try:
    import openturns as ot
except ImportError:
    print("openturns_check: python3-openturns is not installed (scripts/run installs it)")
    sys.exit(2)


def ot_indices(X, Y, N, boot):
    """OpenTURNS' Saltelli and Jansen indices with 95 % bootstrap intervals."""
    out = {}
    for name, alg in (("saltelli", ot.SaltelliSensitivityAlgorithm),
                      ("jansen", ot.JansenSensitivityAlgorithm)):
        a = alg(ot.Sample(X), ot.Sample([[y] for y in Y]), N)
        a.setBootstrapSize(boot)
        a.setConfidenceLevel(0.95)
        s1 = a.getFirstOrderIndices()
        st = a.getTotalOrderIndices()
        i1 = a.getFirstOrderIndicesInterval()
        it = a.getTotalOrderIndicesInterval()
        out[name] = [(s1[i], i1.getLowerBound()[i], i1.getUpperBound()[i],
                      st[i], it.getLowerBound()[i], it.getUpperBound()[i])
                     for i in range(len(X[0]))]
    return out


def agree(em, lo, hi, ot_v, ot_lo, ot_hi, slack=0.01):
    return (lo - slack <= ot_v <= hi + slack) or (ot_lo - slack <= em <= ot_hi + slack)


def check(label, names, X, Y, N, ours):
    """ours[i] = (S1, S1_lo, S1_hi, ST, ST_lo, ST_hi) per input."""
    peer = ot_indices(X, Y, N, 200)
    bad = 0
    for i, n in enumerate(names):
        e = ours[i]
        for est, v in peer.items():
            ok1 = agree(e[0], e[1], e[2], v[i][0], v[i][1], v[i][2])
            okt = agree(e[3], e[4], e[5], v[i][3], v[i][4], v[i][5])
            print("%-28s %-26s S1 emaref %.4f [%.4f, %.4f] OpenTURNS-%s %.4f [%.4f, %.4f] %s; "
                  "ST emaref %.4f [%.4f, %.4f] OpenTURNS-%s %.4f [%.4f, %.4f] %s"
                  % (label, n, e[0], e[1], e[2], est, v[i][0], v[i][1], v[i][2],
                     "agree" if ok1 else "DIFFER", e[3], e[4], e[5], est, v[i][3],
                     v[i][4], v[i][5], "agree" if okt else "DIFFER"))
            bad += (not ok1) + (not okt)
    return bad


def main(argv):
    if len(argv) == 3 and argv[1] == "--ishigami":
        d = json.load(open(argv[2]))
        return check("Ishigami", ["x1", "x2", "x3"], d["X"], d["Y"], d["N"], d["indices"])
    if len(argv) < 4:
        print(__doc__)
        return 2
    rows = list(csv.reader(l for l in open(argv[1]) if not l.startswith("#")))
    head, body = rows[0], rows[1:]
    uq = json.load(open(argv[2]))
    N = uq["sobol"]["N"]
    ucols = [i for i, h in enumerate(head) if h.startswith("u_")]
    names = [head[i][2:] for i in ucols]
    X = [[float(r[i]) for i in ucols] for r in body]
    if len(X) != N * (len(names) + 2):
        print("openturns_check: %d rows, expected N (k + 2) = %d" % (len(X), N * (len(names) + 2)))
        return 2
    bad = 0
    for q in argv[3:]:
        col = head.index(q)
        Y = [float(r[col]) for r in body]
        idx = next(x for x in uq["sobol"]["indices"] if x["quantity"] == q)
        ours = []
        for n in names:
            p = next(x for x in idx["parameters"] if x["parameter"] == n)
            ours.append(tuple(p[k] for k in ("S1", "S1_lo", "S1_hi", "ST", "ST_lo", "ST_hi")))
        bad += check(q, names, X, Y, N, ours)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
