"""Round-trip every benchmark PDDL file through the writer and print a summary.

    .venv/bin/python benchmarks/roundtrip_shared.py [ROOT]

ROOT (default $TAMP_BENCHMARKS, else /work/shared/benchmarks) holds classical/<domain>/*.pddl
and pddlstream/<example>/*.pddl; of the latter only domain and problem files are taken (stream
and optimizer declarations are another language). For each file it checks

    parse(write(parse(f))) == parse(f)              (the model, locations aside)
    write(parse(write(parse(f)))) == write(parse(f))  (the text: idempotence)

and that no written line is wider than the writer's WIDTH. Exit status 1 if any file fails.
These files are not in the repository (the pddlstream ones are GPL), so the tests do not use
this script; tests/lang/test_writer.py runs the same checks on the IPC files in tests/data/.
"""
from __future__ import annotations

import os
import re
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from tampcli.lang import SourceError, parse_file, parse_text  # noqa: E402
from tampcli.lang.syntax_errors import strip_comments  # noqa: E402
from tampcli.lang.writer import WIDTH, write  # noqa: E402

DEFAULT_ROOT = "/work/shared/benchmarks"
_HEADER = re.compile(r"\(\s*define\s*\(\s*(domain|problem|stream)\b")


def files(root: Path) -> list[tuple[str, Path]]:
    """(suite, path) for every classical file and every pddlstream domain or problem file."""
    out = [("classical", p) for p in sorted((root / "classical").glob("*/*.pddl"))]
    for p in sorted((root / "pddlstream").glob("*/*.pddl")):
        m = _HEADER.search(strip_comments(p.read_text(encoding="utf-8", errors="replace").lower()))
        if m and m.group(1) in ("domain", "problem"):
            out.append(("pddlstream", p))
    return out


def roundtrip(path: Path) -> tuple[str, str, str | None]:
    """(kind, written text, None) when the file round-trips, (kind, text, what went wrong) otherwise."""
    try:
        model = parse_file(path)
    except SourceError as exc:
        return "?", "", f"does not parse: {exc.first.message}"
    kind = type(model).__name__.lower()
    text = write(model)
    try:
        again = parse_text(text, f"{path} (written)")
    except SourceError as exc:
        return kind, text, f"written text does not parse: {exc.render()}"
    if again != model:
        return kind, text, "model differs after the round trip"
    if write(again) != text:
        return kind, text, "writing is not idempotent"
    wide = [i for i, line in enumerate(text.splitlines(), 1) if len(line) > WIDTH]
    if wide:
        return kind, text, f"{len(wide)} lines wider than {WIDTH} columns (first: line {wide[0]})"
    return kind, text, None


def main(argv: list[str]) -> int:
    root = Path(argv[0] if argv else os.environ.get("TAMP_BENCHMARKS", DEFAULT_ROOT))
    if not (root / "classical").is_dir():
        print(f"{root}: no classical/ benchmarks here", file=sys.stderr)
        return 2
    start = time.perf_counter()
    counts: dict[tuple[str, str], list[int]] = {}
    failures = []
    size_in = size_out = 0
    for suite, path in files(root):
        kind, text, problem = roundtrip(path)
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
        print(f"{suite:11} {kind:8} {ok:4} / {total:<4} round-trip")
    ok = sum(c[0] for c in counts.values())
    total = sum(c[1] for c in counts.values())
    print(f"{'total':20} {ok:4} / {total:<4} ({size_in / 1e3:.0f} kB read, {size_out / 1e3:.0f} kB written, "
          f"{elapsed:.2f} s)")
    for path, problem in failures:
        print(f"FAIL {path}: {problem}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
