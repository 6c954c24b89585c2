#!/usr/bin/python3
"""A run's history.csv and bodies.csv in the physical units of its case ([physical]).

usage: to_physical.py RUN_DIR

Reads the scales summary.json records and writes RUN_DIR/history_physical.csv (and bodies_physical.csv where
the run has bodies.csv): every column with a dimension multiplied by its scale (x L, u U, t L/U, omega U/L,
forces rho_f U^2 L, torques and the kinetic energy rho_f U^2 L^2, per unit depth), the unit in the header
("t [s]"); pure numbers (step, theta, iterations, ...) as they are. A case without [physical] is an error.
"""
import csv
import json
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from physical_units import dimension, factor, label, scales_of  # noqa: E402


def convert(source, target, scales):
    with open(source, newline="") as f, open(target, "w", newline="") as out:
        reader, writer = csv.reader(f), csv.writer(out)
        header = next(reader, [])
        dims = [dimension(name) for name in header]
        writer.writerow([label(name, scales, d) if d else name for name, d in zip(header, dims)])
        for row in reader:
            writer.writerow([cell if d is None else repr(float(cell) * factor(scales, d))
                             for cell, d in zip(row, dims)])


def main(argv):
    if len(argv) != 1:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    run = pathlib.Path(argv[0])
    try:
        summary = json.loads((run / "summary.json").read_text())
    except (OSError, ValueError) as e:
        print(f"to_physical.py: cannot read {run / 'summary.json'}: {e}", file=sys.stderr)
        return 1
    scales = scales_of(summary)
    if scales is None:
        print(f"to_physical.py: {run} is a case without [physical]: its outputs are already its units",
              file=sys.stderr)
        return 1
    for name in ("history", "bodies"):
        if (run / f"{name}.csv").is_file():
            convert(run / f"{name}.csv", run / f"{name}_physical.csv", scales)
            print(f"wrote {run / f'{name}_physical.csv'} ({scales['units']['system']} units)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
