#!/usr/bin/python3
"""Tables of tests/benchmarks/de_comparison's CSV files (one per dimension and budget): per
problem, the median final error over the seeds and the worst seed, of FlapIR's L-SHADE-NLPSR
(the default), L-SHADE as published and jSO, and of each fixed-population optimiser at its best
population (20, 50 or 100, chosen per problem by median: the peer as well tuned as it can be),
and the verdict of L-SHADE-NLPSR against the better of pagmo's sade and de1220 by a two-sided
Mann-Whitney U test (p < 0.05); below each table the same verdicts' count for L-SHADE.
Errors below 1e-8 count as 0 (the CEC competitions' rule), so solved problems tie. SciPy's
differential_evolution comes from tests/benchmarks/scipy_comparison.py's d<D>_b<budget>_scipy.csv
beside each file, when it has been run, with its own verdict column.
Usage: compare_de.py CSV...   prints the Markdown tables"""
import os
import csv
import statistics
import sys

from scipy.stats import mannwhitneyu

SOLVED = 1e-8
DEFAULT = "FlapIR L-SHADE-NLPSR"
PUBLISHED = "FlapIR L-SHADE"  # as published: its verdicts counted below each table
OWN_POPULATION = (DEFAULT, PUBLISHED, "FlapIR jSO")  # population rules of their own
PEERS = ("pagmo sade", "pagmo de1220")
SCIPY = "scipy differential_evolution"
COLUMNS = (DEFAULT, PUBLISHED, "FlapIR jSO", "pagmo sade", "pagmo de1220", "pagmo de", SCIPY,
           "FlapIR jDE rand/1/bin", "FlapIR jDE rand/1/exp")


def error(text):
    v = float(text)
    return 0.0 if v < SOLVED else v


def fmt(v):
    return "0" if v == 0.0 else "%.3g" % v


def verdict(ours, peer):
    """Our optimiser's verdict against `peer`, each (median, population, values): "ahead", "tie" or
    "behind" by a two-sided Mann-Whitney U test at p < 0.05, with p."""
    if ours[2] == peer[2] or (max(ours[2]) == 0.0 and max(peer[2]) == 0.0):
        p = 1.0
    else:
        p = mannwhitneyu(ours[2], peer[2], alternative="two-sided").pvalue
    word = "tie" if p >= 0.05 else ("ahead" if ours[0] < peer[0] or (
        ours[0] == peer[0] and sum(ours[2]) < sum(peer[2])) else "behind")
    return word, p


def table(path):
    results, dimension, budget, seeds = {}, "", "", 0
    scipy_path = path[:-len(".csv")] + "_scipy.csv"
    for part in [path] + ([scipy_path] if os.path.exists(scipy_path) else []):
        with open(part) as f:
            for r in csv.DictReader(f):
                values = [error(x) for x in r["values"].split(";")]
                dimension, budget, seeds = r["dimension"], r["evaluations"], len(values)
                results.setdefault(r["problem"], {}).setdefault(r["optimiser"], []).append(
                    (statistics.median(values), int(r["population"]), values))
    head = ["problem"] + [c.replace("FlapIR ", "").replace(" differential_evolution", " DE")
                          for c in COLUMNS] + [
        "L-SHADE-NLPSR against the better of sade and de1220", "L-SHADE-NLPSR against SciPy"]
    out = ["%s variables, %s evaluations, %d seeds: median error (worst seed), population in "
           "brackets for the fixed-population optimisers (the best of 20, 50, 100 per problem)"
           % (dimension, budget, seeds), "", "| " + " | ".join(head) + " |",
           "|---" * len(head) + "|"]
    tally = {"ahead": 0, "tie": 0, "behind": 0}
    scipy_tally = {"ahead": 0, "tie": 0, "behind": 0}
    published_tally = {"ahead": 0, "tie": 0, "behind": 0}
    for problem, by in results.items():
        best = {o: min(runs, key=lambda t: t[0]) for o, runs in by.items()}
        cells = [problem]
        for o in COLUMNS:
            if o not in best:
                cells.append("not run")
                continue
            m, pop, values = best[o]
            cell = "%s (%s)" % (fmt(m), fmt(max(values)))
            if o not in OWN_POPULATION:
                cell += " [%d]" % pop
            cells.append(cell)
        ours = best[DEFAULT]
        better_peer = min((best[o] for o in PEERS), key=lambda t: t[0])
        word, p = verdict(ours, better_peer)
        tally[word] += 1
        if PUBLISHED in best:
            published_tally[verdict(best[PUBLISHED], better_peer)[0]] += 1
        cells.append("%s (p = %.2g)" % (word, p))
        if SCIPY in best:
            word, p = verdict(ours, best[SCIPY])
            scipy_tally[word] += 1
            cells.append("%s (p = %.2g)" % (word, p))
        else:
            cells.append("not run")
        out.append("| " + " | ".join(cells) + " |")
    out += ["", "L-SHADE-NLPSR against the better of sade and de1220: ahead on %(ahead)d, tied on "
            "%(tie)d, behind on %(behind)d." % tally]
    if sum(scipy_tally.values()):
        out += ["L-SHADE-NLPSR against SciPy: ahead on %(ahead)d, tied on %(tie)d, behind on %(behind)d."
                % scipy_tally]
    if sum(published_tally.values()):
        out += ["L-SHADE (as published) against the better of sade and de1220: ahead on %(ahead)d, "
                "tied on %(tie)d, behind on %(behind)d." % published_tally]
    return "\n".join(out + [""])


def main():
    print("# FlapIR's optimisers against pagmo2's DE family and SciPy's differential_evolution\n\n"
          "Written by scripts/compare_de.sh (README, \"The optimiser against pagmo2\"); every "
          "seed's value is in the CSV files.\n")
    print("\n".join(table(path) for path in sys.argv[1:]))


if __name__ == "__main__":
    main()
