#!/usr/bin/python3
"""Print the Table-2 numbers of runs beside the paper's.

usage: table2.py CASE=RUN_DIR [CASE=RUN_DIR ...]   (e.g. C100=results/demo)
Reads RUN_DIR/summary.json and cases/paper/table2.csv (the paper's Table 2).
"""
import csv
import json
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent


def paper_table():
    with open(ROOT / "cases" / "paper" / "table2.csv") as f:
        return {row["case"]: row for row in csv.DictReader(f)}


def relative(value, reference):
    return "" if value is None else f"{100.0 * (value - reference) / abs(reference):+.2f}%"


def main(args):
    if not args:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    paper = paper_table()
    print(f"{'case':7} {'d/dx':>5} {'t(y=6)':>9} {'paper':>9} {'diff':>8}   {'u_y(y=6)':>9} {'paper':>9} {'diff':>8}")
    for arg in args:
        name, _, run_dir = arg.partition("=")
        summary = json.loads((pathlib.Path(run_dir) / "summary.json").read_text())
        ref = paper[name]
        t, uy = summary["t_at_y6"], summary["uy_at_y6"]
        pt, puy = float(ref["paper_t_at_y6"]), float(ref["paper_uy_at_y6"])
        fmt = lambda v, spec: "never" if v is None else format(v, spec)
        print(f"{name:7} {summary['resolution']:5g} {fmt(t, '9.4f')} {pt:9.4f} {relative(t, pt):>8}   "
              f"{fmt(uy, '9.4f')} {puy:9.4f} {relative(uy, puy):>8}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
