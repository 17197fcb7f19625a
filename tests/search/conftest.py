import pytest


@pytest.fixture
def compiled_allowed(monkeypatch):
    """The compiled kernels' own tests run them even when TAMP_PURE_PYTHON is set for the rest."""
    monkeypatch.delenv("TAMP_PURE_PYTHON", raising=False)
