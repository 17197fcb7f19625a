"""What the bench tests share: paths."""
from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SMOKE = ROOT / "examples" / "bench" / "smoke.toml"
DATA = ROOT / "tests" / "data"
