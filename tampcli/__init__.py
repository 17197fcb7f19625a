"""tamp: Task and Motion Planning toolchain."""
import time

__version__ = "0.1.0"
STARTED_NS = time.time_ns()     # when this process started tamp: 0 on a run file's clock (record/writer.py)
