import sys
from pathlib import Path

# run_fixtures.run_cli (the command line in-process) is shared with tests/record
sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "record"))
