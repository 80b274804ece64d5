#!/usr/bin/env python3
"""Compare two certified reference solutions of `emaref reference` (issue 9).

    python3 scripts/check/compare-reference.py OLD.json NEW.json

For every sampled quantity q: max over the samples of |new - old| (from the
decimal columns, which carry only certified digits, read exactly), against
the old and the new certified bounds (samples.max_abs_difference.q); for
every exact harmonic |new - old| / |old| against the certified digits,
the largest relative change of the decimal strings and of the nearest
doubles, and each file's state change per period (harmonics files).
The two agree when every difference is within the larger of the two
bounds (plus one unit of the last printed digit of each). Exit status 0
when they agree, 1 otherwise."""
import csv, json, os, sys
from decimal import Decimal, getcontext

getcontext().prec = 80


def load(path):
    with open(path) as f:
        j = json.load(f)
    rows = []
    sfile = (j.get("samples") or {}).get("file")
    if sfile:
        with open(os.path.join(os.path.dirname(path), sfile)) as f:
            rows = list(csv.DictReader(l for l in f if not l.startswith("#")))
    return j, rows


def ulp(s):
    """one unit of the last printed digit of a decimal string"""
    if s in ("0", ""):
        return Decimal(0)
    d = Decimal(s)
    return Decimal(1).scaleb(d.as_tuple().exponent)


def main():
    old, orows = load(sys.argv[1])
    new, nrows = load(sys.argv[2])
    ok = True
    if orows or nrows:
        if len(orows) != len(nrows):
            print("sample counts differ: %d vs %d" % (len(orows), len(nrows)))
            return 1
        bo = old["samples"]["max_abs_difference"]
        bn = new["samples"]["max_abs_difference"]
        do = old["samples"]["certified_digits"]
        dn = new["samples"]["certified_digits"]
        print("%-10s %6s %6s %12s %12s %12s %8s" % ("quantity", "d_old", "d_new", "max|new-old|",
                                                 "bound_old", "bound_new", "ratio"))
        worst = 0
        for q in bo:
            m, lim = Decimal(0), Decimal(0)
            for a, b in zip(orows, nrows):
                d = abs(Decimal(b[q]) - Decimal(a[q]))
                l = Decimal(max(bo[q] or 0, bn[q] or 0)) + ulp(a[q]) + ulp(b[q])
                if d > m:
                    m = d
                if l > 0 and d / l > lim:
                    lim = d / l
            worst = max(worst, float(lim))
            print("%-10s %6s %6s %12.3e %12.3e %12.3e %8.3f" % (q, do[q], dn[q], float(m), bo[q] or 0,
                                                          bn[q] or 0, float(lim)))
        print("samples: worst |new - old| / (larger certified bound + last digits) = %.3g" % worst)
        ok = ok and worst <= 1
    ho, hn = old["harmonics"].get("exact_decimal", {}), new["harmonics"].get("exact_decimal", {})
    if ho:
        worst, rel = 0, (0.0, "")
        for ch in ho:
            for k, (a, b) in enumerate(zip(ho[ch], hn[ch])):
                da, db = Decimal(a), Decimal(b)
                lim = max(ulp(a), ulp(b)) * 2
                d = abs(da - db)
                r = float(d / lim) if lim else 0.0
                worst = max(worst, r)
                if da and float(d / abs(da)) > rel[0]:
                    rel = (float(d / abs(da)), "%s P%d" % (ch, k + 1))
                print("%-8s P%d  old %s  new %s  digits %s/%s  |d|/last-digit %.2f" % (
                    ch, k + 1, a, b, old["harmonics"]["certified_digits"][ch][k],
                    new["harmonics"]["certified_digits"][ch][k], r))
        print("harmonics: worst |new - old| / (2 units of the coarser last digit) = %.3g" % worst)
        print("harmonics: largest |new - old| / |old| = %.3g (%s)" % rel)
        # the nearest doubles (harmonics.exact) and the state change per period
        eo, en = old["harmonics"].get("exact", {}), new["harmonics"].get("exact", {})
        drel = (0.0, "")
        for ch in eo:
            for k, (a, b) in enumerate(zip(eo[ch], en[ch])):
                if a and abs(b - a) / abs(a) > drel[0]:
                    drel = (abs(b - a) / abs(a), "%s P%d" % (ch, k + 1))
        print("harmonics: largest relative change of the nearest doubles = %.3g (%s)" % drel)
        for w, j in (("old", old), ("new", new)):
            pp = j["harmonics"].get("per_period") or {}
            if pp.get("state_change"):
                print("state change per period (%s): %s" % (
                    w, ", ".join("%.2g" % x for x in pp["state_change"])))
        ok = ok and worst <= 1
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
