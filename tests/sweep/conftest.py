"""One LocalCluster of 2 single-threaded workers for the whole session (started once: about 2 s)."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest

TEST_WORKERS = 2


@pytest.fixture(scope="session")
def dask_client() -> Iterator[Any]:
    from tether_ros.sweep.cluster import dask_client as make_client

    with make_client(workers=TEST_WORKERS) as client:
        yield client
