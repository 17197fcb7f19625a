"""Fixtures shared by the front-end tests."""
from __future__ import annotations

import pytest


@pytest.fixture(scope="session")
def file_of_50_mb(tmp_path_factory):
    """A 50 MB file that starts like PDDL; made once, sparse where the file system allows."""
    path = tmp_path_factory.mktemp("huge") / "huge.pddl"
    with open(path, "wb") as f:
        f.write(b"(define (domain huge)")
        f.truncate(50 * 1024 * 1024)
    return path
