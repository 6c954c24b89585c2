#!/usr/bin/python3
"""Run-level fuzzing (make fuzz-runs): the numbers of shipped cases mutated, each mutant that `isph check`
accepts run for a few steps under a time and a memory limit, the outcomes counted.

A mutant is one case file with one to three of its numbers changed (scaled by powers of ten, negated, set to
0, 1, huge or tiny, nudged), run as `isph run CASE --set numerics.max_steps=3` at a small resolution (unless
the resolution is the number mutated). Fine outcomes: refused by `isph check` or `isph run` (status 2), ran
(0), stopped numerically (3). Findings: a signal or another status, a run past the time limit (a hang), or a
run stopped by the memory limit (std::bad_alloc: nothing refused the case before it exhausted memory). Each
finding's case is saved under results/fuzz-runs/findings/ with the command that replays it; a finding
copied into fuzz/runs/ is replayed first on every later run (--known), until its outcome is fine.
"""
import argparse
import json
import os
import random
import re
import resource
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CASES = [
    "cases/paper/C100.toml",
    "cases/examples/settling_ellipse.toml",
    "cases/examples/settling_polygon.toml",
    "cases/examples/two_disks_drafting.toml",
    "cases/examples/settling_disk_cgs.toml",
    "cases/verification/couette.toml",
    "cases/verification/rotating_disk.toml",
    "cases/verification/cylinder_array.toml",
]
STEPS = ["numerics.max_steps=3", "output.plots=false"]
SMALL_RESOLUTIONS = [6, 8, 10, 12, 16, 20]  # the first at which the unmutated case runs is used
FINE = {"rejected by check", "refused by run (2)", "ran (0)", "numerical failure (3)"}

NUMBER = re.compile(r"(?<![\w.+-])[+-]?(?:\d+\.?\d*(?:[eE][+-]?\d+)?|inf|nan)(?![\w.])")
KEY = re.compile(r"^\s*([A-Za-z_][\w-]*)\s*=")
SECTION = re.compile(r"^\s*\[\[?\s*([\w.-]+)\s*\]\]?")


def code_spans(line):
    """The parts of a TOML line outside strings and comments, as (start, end) pairs."""
    spans, start, k, quote = [], 0, 0, None
    while k < len(line):
        c = line[k]
        if quote:
            if c == "\\" and quote == '"':
                k += 1
            elif c == quote:
                quote, start = None, k + 1
        elif c in "\"'":
            spans.append((start, k))
            quote = c
        elif c == "#":
            break
        k += 1
    if not quote:
        spans.append((start, k))
    return spans


def numbers_of(text):
    """Every number literal of a case outside strings and comments: (offset, literal, dotted key)."""
    found, section, offset, bodies = [], "", 0, -1
    for line in text.splitlines(keepends=True):
        if m := SECTION.match(line):
            section = m.group(1)
            if section == "bodies":
                bodies += 1
        key = KEY.match(line)
        name = key.group(1) if key else "?"
        where = f"bodies.{bodies}.{name}" if section == "bodies" else f"{section}.{name}"
        for a, b in code_spans(line):
            for m in NUMBER.finditer(line, a, b):
                found.append((offset + m.start(), m.group(0), where))
        offset += len(line)
    return found


def mutate_number(literal, rng):
    """Another literal for `literal`: an integer stays an integer where it can (TOML types matter)."""
    is_int = re.fullmatch(r"[+-]?\d+", literal) is not None
    x = float(literal)
    choice = rng.randrange(5)
    if choice == 0:
        y = x * 10.0 ** rng.choice([-6, -3, -2, -1, 1, 2, 3, 6])
    elif choice == 1:
        y = rng.choice([0.0, 1.0, -1.0, 1e-12, 1e12, 1e300, -1e300, 5e-324, 2.0**31, 2.0**63 - 1024])
    elif choice == 2:
        y = -x
    elif choice == 3:
        y = x * (1.0 + rng.choice([-1e-9, 1e-9, -0.01, 0.01, -0.5, 0.5]))
    else:
        y = x + rng.choice([-2.0, -1.0, 1.0, 2.0])
    if is_int and abs(y) < 2.0**63:
        return str(int(round(y)))
    return repr(y)


def mutate(text, rng):
    """The case text with one to three of its numbers replaced, and what was changed."""
    numbers = numbers_of(text)
    picked = rng.sample(numbers, min(len(numbers), rng.choice([1, 1, 2, 3])))
    changes = []
    for offset, literal, key in sorted(picked, reverse=True):
        new = mutate_number(literal, rng)
        text = text[:offset] + new + text[offset + len(literal):]
        changes.append((key, literal, new))
    return text, changes[::-1]


def limited(memory_mb):
    def apply():
        limit = memory_mb * 1024 * 1024
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
    return apply


def run(command, seconds, memory_mb):
    """(status or None on timeout, stderr); a negative status is the signal that ended it."""
    process = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                               text=True, errors="replace", preexec_fn=limited(memory_mb),
                               start_new_session=True)
    try:
        _, err = process.communicate(timeout=seconds)
        return process.returncode, err
    except subprocess.TimeoutExpired:
        try:
            os.killpg(process.pid, signal.SIGKILL)  # the whole group: a run and whatever it started
        except ProcessLookupError:
            pass
        _, err = process.communicate()
        return None, err


def outcome_of(stage, status, err):
    if status is None:
        return f"{stage}: timeout"
    if status < 0:
        return f"{stage}: signal {signal.Signals(-status).name}"
    if "runtime error:" in err or "AddressSanitizer" in err:
        return f"{stage}: sanitizer"
    if status == 2 and re.search(r"bad_alloc|length_error|out of memory|cannot allocate", err):
        return f"{stage}: memory limit"
    if stage == "check":
        return "rejected by check" if status == 2 else "accepted" if status == 0 else f"check: exit {status}"
    fine = {0: "ran (0)", 2: "refused by run (2)", 3: "numerical failure (3)"}
    return fine.get(status, f"run: exit {status}")


def small_resolution(isph, case, work, args):
    """The first of SMALL_RESOLUTIONS at which the unmutated case passes check and three steps, or None when
    it fails at every one (then it runs at its own resolution)."""
    text = (ROOT / case).read_text()
    for r in SMALL_RESOLUTIONS:
        overrides = STEPS + [f"numerics.resolution={r}"]
        outcome, _ = check_and_run(isph, text, overrides, work, args)
        if outcome == "ran (0)":
            return r
    return None


def command_of(isph, verb, path, overrides, out=None):
    command = [str(isph), verb, str(path)]
    if out is not None:
        command += ["--out", str(out), "--threads", "1"]
    for o in overrides:
        command += ["--set", o]
    return command


def check_and_run(isph, text, overrides, work, args):
    path = work / "case.toml"
    path.write_text(text)
    status, err = run(command_of(isph, "check", path, overrides), args.timeout, args.memory_mb)
    outcome = outcome_of("check", status, err)
    if outcome != "accepted":
        return outcome, err
    shutil.rmtree(work / "out", ignore_errors=True)
    status, err = run(command_of(isph, "run", path, overrides, work / "out"), args.timeout, args.memory_mb)
    return outcome_of("run", status, err), err


def replay(isph, path, work, args):
    """The outcome of a saved finding, run with the overrides on its "# set:" line."""
    text = Path(path).read_text()
    m = re.search(r"^# set: (\[.*\])$", text, re.M)
    overrides = json.loads(m.group(1)) if m else list(STEPS)
    return check_and_run(isph, text, overrides, work, args)[0]


def save_finding(path, outcome, seconds, case, changes, overrides, err, text):
    changed = "; ".join(f"{k}: {a} -> {b}" for k, a, b in changes)
    shown = path.relative_to(ROOT) if path.is_relative_to(ROOT) else path
    replay_command = " ".join(command_of("build/isph", "run", shown, overrides, "results/fuzz-runs/replay"))
    tail = "".join(f"# {line}\n" for line in err.strip().splitlines()[-5:])
    path.write_text(f"# fuzz-runs finding: {outcome} after {seconds:.1f} s, from {case}\n"
                    f"# changed: {changed}\n# set: {json.dumps(overrides)}\n# replay: {replay_command}\n"
                    f"{tail}{text}")
    return changed


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=200, help="mutants to try (default 200)")
    parser.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    parser.add_argument("--timeout", type=float, default=30.0,
                        help="seconds a check or a run may take (default 30)")
    parser.add_argument("--memory-mb", type=int, default=4096, help="address-space limit in MiB (default 4096)")
    parser.add_argument("--isph", default=str(ROOT / "build" / "isph"), help="the isph binary")
    parser.add_argument("--out", default=str(ROOT / "results" / "fuzz-runs"), help="output directory")
    parser.add_argument("--cases", nargs="*", default=CASES, help="cases to mutate (paths from the repo)")
    parser.add_argument("--known", default=str(ROOT / "fuzz" / "runs"),
                        help="saved findings replayed first (default fuzz/runs; '' for none)")
    args = parser.parse_args()
    rng = random.Random(args.seed)
    out = Path(args.out)
    work, findings_dir = out / "work", out / "findings"
    shutil.rmtree(findings_dir, ignore_errors=True)
    work.mkdir(parents=True, exist_ok=True)
    findings_dir.mkdir(parents=True)

    known = {}
    for path in sorted(Path(args.known).glob("*.toml")) if args.known else []:
        known[path.name] = replay(args.isph, path, work, args)
        print(f"fuzz-runs: known finding {path.name}: {known[path.name]}"
              f"{'' if known[path.name] in FINE else '  <- still a finding'}", flush=True)

    resolutions = {}
    for case in args.cases:
        resolutions[case] = small_resolution(args.isph, case, work, args)
        print(f"fuzz-runs: {case} at resolution {resolutions[case] or 'of the file'}", flush=True)

    counts, findings, start = {}, [], time.time()
    for n in range(args.runs):
        case = rng.choice(args.cases)
        text, changes = mutate((ROOT / case).read_text(), rng)
        overrides = list(STEPS)
        if resolutions[case] and not any(key == "numerics.resolution" for key, _, _ in changes):
            overrides.append(f"numerics.resolution={resolutions[case]}")
        began = time.time()
        outcome, err = check_and_run(args.isph, text, overrides, work, args)
        seconds = time.time() - began
        counts[outcome] = counts.get(outcome, 0) + 1
        if outcome not in FINE:
            path = findings_dir / f"{n:04d}-{re.sub(r'[^a-z0-9]+', '-', outcome.lower()).strip('-')}.toml"
            changed = save_finding(path, outcome, seconds, case, changes, overrides, err, text)
            findings.append({"outcome": outcome, "case": case, "changes": changes, "file": str(path),
                             "seconds": round(seconds, 1)})
            print(f"fuzz-runs: FINDING {outcome} ({seconds:.1f} s): {case}: {changed} -> {path}", flush=True)
        if (n + 1) % 25 == 0:
            print(f"fuzz-runs: {n + 1}/{args.runs} in {time.time() - start:.0f} s: {counts}", flush=True)

    still = sorted(name for name, outcome in known.items() if outcome not in FINE)
    summary = {"runs": args.runs, "seed": args.seed, "timeout_s": args.timeout, "memory_mb": args.memory_mb,
               "seconds": round(time.time() - start), "counts": counts, "findings": findings,
               "known": known}
    (out / "summary.json").write_text(json.dumps(summary, indent=1) + "\n")
    print(f"fuzz-runs: {args.runs} mutants in {summary['seconds']} s")
    for outcome, count in sorted(counts.items(), key=lambda item: -item[1]):
        print(f"  {count:5d}  {outcome}{'' if outcome in FINE else '  <- finding'}")
    print(f"fuzz-runs: {len(findings)} new finding(s) in {findings_dir}; {len(still)} of {len(known)} known "
          f"finding(s) in {args.known} still fail; summary in {out / 'summary.json'}")
    return 1 if findings or still else 0


if __name__ == "__main__":
    sys.exit(main())
