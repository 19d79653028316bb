#!/usr/bin/env python3
"""Where the steps of a UCS test go (benches/README.md, issue 32): replays the stop rule of
`protocol::platens::PeakWatch` on committed histories (`figures/<study>/history_*ucs*.csv`) and
prints, per study, when cracking starts relative to the peak and what a smaller post-peak stop
would save and whether it would move the peak. Run from the repository root:

    python3 benches/step_levers.py quick design design35
"""
import csv
import glob
import sys


def load(path):
    rows = list(csv.DictReader(open(path)))
    return ([float(r["stress_pa"]) for r in rows], [int(r["step"]) for r in rows],
            [int(r["cracks"]) for r in rows])


def stop_at(stress, cracks, drop):
    """First sample below (1 - drop) x the running peak with cracks formed since the peak."""
    peak = 0
    for k, s in enumerate(stress):
        if s > stress[peak]:
            peak = k
        if s < (1 - drop) * stress[peak] and cracks[k] > cracks[peak]:
            return k
    return len(stress) - 1


for study in sys.argv[1:] or ["quick"]:
    files = sorted(glob.glob(f"figures/{study}/history_ucs_*.csv"))
    files.append(f"figures/{study}/history_calibration_ucs.csv")
    tests = [load(f) for f in files]
    onsets = {f: [] for f in (0, 0.01, 0.05)}
    for stress, steps, cracks in tests:
        p = stress.index(max(stress))
        for f in onsets:
            k = next(k for k, c in enumerate(cracks) if c >= max(1, f * cracks[p]))
            onsets[f].append(steps[k] / steps[p])
    print(f"{study}: {len(tests)} tests; steps to the first crack / to the peak "
          f"{sum(onsets[0]) / len(tests):.2f}, to 1 % of the peak's cracks "
          f"{sum(onsets[0.01]) / len(tests):.2f}, to 5 % {sum(onsets[0.05]) / len(tests):.2f}; "
          f"stop / peak steps {sum(t[1][-1] / t[1][t[0].index(max(t[0]))] for t in tests) / len(tests):.2f}")
    for drop in (0.05, 0.1, 0.2):
        moved, worst, saved = 0, 0.0, []
        for stress, steps, cracks in tests:
            k = stop_at(stress, cracks, drop)
            loss = 1 - max(stress[: k + 1]) / max(stress)
            moved += loss > 1e-12
            worst = max(worst, loss)
            saved.append(1 - steps[k] / steps[-1])
        print(f"  stop at a {100 * drop:.0f} % drop: peak moved in {moved}, by up to {100 * worst:.1f} %;"
              f" steps saved {100 * sum(saved) / len(saved):.0f} % (min {100 * min(saved):.0f} %)")
