import sys
from pathlib import Path

# helper modules of this folder (plan_mutants, validation_oracles) are imported by name
sys.path.insert(0, str(Path(__file__).resolve().parent))
