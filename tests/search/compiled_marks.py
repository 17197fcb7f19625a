"""The marks every compiled kernel's own test module carries: skipped, with the reason, when tamp was
installed without a C compiler, and run compiled even when TAMP_PURE_PYTHON is set for the rest."""
import pytest


def compiled_only(missing: bool, what: str, fallback: str) -> list:
    return [pytest.mark.skipif(missing, reason=f"tamp was installed without its compiled {what} "
                                               f"(no C compiler at install time); {fallback}"),
            pytest.mark.usefixtures("compiled_allowed")]
