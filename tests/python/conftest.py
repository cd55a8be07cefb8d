import os
import sys

import pytest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import shs  # noqa: E402  (PYTHONPATH=build/python, set by CTest)


@pytest.fixture(scope="session")
def small_set():
    return shs.bake(degree=4, candidates=1 << 14, seed=3)
