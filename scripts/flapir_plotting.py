"""What FlapIR's plotting scripts share (plot_report.py, plot_validation.py): the figure style
and reading a CSV file by columns. Debian's python3-matplotlib; no display needed (Agg)."""
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

plt.rcParams.update({"font.size": 10, "axes.grid": True, "grid.alpha": 0.3, "figure.dpi": 110,
                     "savefig.bbox": "tight"})


def read_columns(path):
    """The CSV file at `path` as {column name: [values]}: numbers (including FlapIR's "nan",
    "inf") as floats, other cells as their text."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]

    def value(text):
        try:
            return float(text)
        except ValueError:
            return text

    return {name: [value(r[i]) for r in body] for i, name in enumerate(header)}
