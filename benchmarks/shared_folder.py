"""Where the shared benchmark files are, for the scripts in this folder.

$TAMP_SHARED where it is set, else the nearest folder `shared` with a `benchmarks` folder beside
the checkout or above it (a worktree stands a level deeper than the main checkout)."""
from __future__ import annotations

import os
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def shared_benchmarks(*parts: str) -> Path:
    """shared/benchmarks/PARTS (the path even where it does not exist: the scripts say so)."""
    if os.environ.get("TAMP_SHARED"):
        shared = Path(os.environ["TAMP_SHARED"])
    else:
        shared = next((p / "shared" for p in ROOT.parents if (p / "shared" / "benchmarks").is_dir()),
                      ROOT.parent / "shared")
    return shared.joinpath("benchmarks", *parts)
