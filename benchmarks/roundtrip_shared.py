"""Round-trip every benchmark PDDL, HDDL and stream file through the writers and print a summary.

    .venv/bin/python benchmarks/roundtrip_shared.py [ROOT]

ROOT (default $TAMP_BENCHMARKS, else the shared benchmarks: shared_folder.py) holds classical/<domain>/*.pddl,
htn/<domain>/*.hddl and pddlstream/<example>/*.pddl (domains, problems, stream files; each file
read with the grammar tamp picks for it). For each file it checks

    parse(write(parse(f))) == parse(f)              (the model, locations aside)
    write(parse(write(parse(f)))) == write(parse(f))  (the text: idempotence)

and that no written line is wider than the writer's WIDTH: a failure for the classical and
pddlstream files, counted but allowed for HDDL, whose generated files have atoms and predicate
declarations longer than a line (the writers never break an atom). Exit status 1 if any file
fails. These files are not in the repository (the pddlstream ones are GPL), so the tests do not
use this script; tests/lang/test_writer.py and test_hddl_stream_writer.py run the same checks on
the files in tests/data/ and examples/.
"""
from __future__ import annotations

import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from tampcli.lang import SourceError, parse_file, parse_text  # noqa: E402
from tampcli.lang.canonical import write  # noqa: E402
from tampcli.lang.detect import grammar_of  # noqa: E402
from tampcli.lang.writer import WIDTH  # noqa: E402
from shared_folder import shared_benchmarks  # noqa: E402

DEFAULT_ROOT = shared_benchmarks()
WIDE_ALLOWED = {"htn"}


def files(root: Path) -> list[tuple[str, Path]]:
    """(suite, path) for every classical, HTN and pddlstream file."""
    out = [("classical", p) for p in sorted((root / "classical").glob("*/*.pddl"))]
    out += [("htn", p) for p in sorted((root / "htn").glob("*/*.hddl"))]
    out += [("pddlstream", p) for p in sorted((root / "pddlstream").glob("*/*.pddl"))]
    return out


def roundtrip(path: Path) -> tuple[str, str, str | None, int]:
    """(kind, written text, what went wrong or None, lines wider than WIDTH)."""
    grammar = grammar_of(path)
    try:
        model = parse_file(path, grammar)
    except SourceError as exc:
        return "?", "", f"does not parse: {exc.first.message}", 0
    kind = type(model).__name__.lower()
    text = write(model)
    try:
        again = parse_text(text, f"{path} (written)", grammar)
    except SourceError as exc:
        return kind, text, f"written text does not parse: {exc.render()}", 0
    if again != model:
        return kind, text, "model differs after the round trip", 0
    if write(again) != text:
        return kind, text, "writing is not idempotent", 0
    return kind, text, None, sum(1 for line in text.splitlines() if len(line) > WIDTH)


def main(argv: list[str]) -> int:
    root = Path(argv[0] if argv else os.environ.get("TAMP_BENCHMARKS") or DEFAULT_ROOT)
    if not (root / "classical").is_dir():
        print(f"{root}: no classical/ benchmarks here", file=sys.stderr)
        return 2
    start = time.perf_counter()
    counts: dict[tuple[str, str], list[int]] = {}
    failures = []
    size_in = size_out = 0
    wide_files = 0
    for suite, path in files(root):
        kind, text, problem, wide = roundtrip(path)
        if problem is None and wide:
            if suite in WIDE_ALLOWED:
                wide_files += 1
            else:
                problem = f"{wide} lines wider than {WIDTH} columns"
        ok_total = counts.setdefault((suite, kind), [0, 0])
        ok_total[1] += 1
        if problem is None:
            ok_total[0] += 1
            size_in += path.stat().st_size
            size_out += len(text)
        else:
            failures.append((path, problem))
    elapsed = time.perf_counter() - start
    for (suite, kind), (ok, total) in sorted(counts.items()):
        print(f"{suite:11} {kind:14} {ok:4} / {total:<4} round-trip")
    ok = sum(c[0] for c in counts.values())
    total = sum(c[1] for c in counts.values())
    print(f"{'total':26} {ok:4} / {total:<4} ({size_in / 1e3:.0f} kB read, {size_out / 1e3:.0f} kB written, "
          f"{elapsed:.2f} s)")
    if wide_files:
        print(f"{wide_files} HDDL files have lines wider than {WIDTH} columns (unbreakable atoms)")
    for path, problem in failures:
        print(f"FAIL {path}: {problem}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
