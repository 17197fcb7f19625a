"""tamp: Task and Motion Planning toolchain."""
__version__ = "0.1.0"
