#!/usr/bin/python3
"""Table of tests/benchmarks/pareto_comparison's CSV: per problem, the true front's hypervolume
and each optimiser's median hypervolume over the seeds with its worst seed and its failed
seeds (below half the true front's: collapsed towards a point or stuck on a local front), and the verdict of FlapIR's DEMO (the
default for several objectives) against the better-median of pagmo's NSGA-II at its defaults
and at Deb's settings, by a two-sided Mann-Whitney U test (p < 0.05).
Usage: compare_pareto.py CSV   prints the Markdown table"""
import csv
import statistics
import sys

from scipy.stats import mannwhitneyu

DEFAULT = "FlapIR DEMO"
PEERS = ("pagmo nsga2 (its defaults)", "pagmo nsga2 (Deb's settings)")
COLUMNS = (DEFAULT, "FlapIR GDE3") + PEERS


def main(path):
    results, population, budget, seeds = {}, "", "", 0
    with open(path) as f:
        for r in csv.DictReader(f):
            values = [float(x) for x in r["values"].split(";")]
            population, budget, seeds = r["population"], r["evaluations"], len(values)
            results.setdefault(r["problem"], {"true": float(r["true_front_hypervolume"])})[r["optimiser"]] = (
                values, int(r["failed_seeds"]))
    head = ["problem", "true front"] + [c.replace("FlapIR ", "") for c in COLUMNS] + [
        "DEMO against the better NSGA-II"]
    print("Population %s, %s evaluations, %d seeds: median hypervolume at 1.1 in every objective "
          "(worst seed; failed seeds, below half the true front's, when any)" % (population, budget, seeds))
    print()
    print("| " + " | ".join(head) + " |")
    print("|---" * len(head) + "|")
    tally = {"ahead": 0, "tie": 0, "behind": 0}
    for problem, by in results.items():
        cells = [problem, "%.4f" % by["true"]]
        for o in COLUMNS:
            values, failed = by[o]
            cells.append("%.4f (%.4f)%s" % (statistics.median(values), min(values),
                                            ", %d failed" % failed if failed else ""))
        ours = by[DEFAULT][0]
        peer = max((by[o][0] for o in PEERS), key=statistics.median)
        p = 1.0 if ours == peer else mannwhitneyu(ours, peer, alternative="two-sided").pvalue
        verdict = "tie" if p >= 0.05 else (
            "ahead" if statistics.median(ours) > statistics.median(peer) else "behind")
        tally[verdict] += 1
        cells.append("%s (p = %.2g)" % (verdict, p))
        print("| " + " | ".join(cells) + " |")
    print()
    print("DEMO against the better NSGA-II: ahead on %(ahead)d, tied on %(tie)d, behind on %(behind)d." % tally)


if __name__ == "__main__":
    main(sys.argv[1])
