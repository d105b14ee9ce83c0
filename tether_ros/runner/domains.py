"""ROS domain ids for runs and tests: one free id reserved per run, so that concurrent runs never share one.

A run of ``tether sim`` (and every ROS test) holds an exclusive ``flock`` on a lock file named after its
domain id for as long as it talks over DDS. The kernel drops the lock when the holder exits, however it
exits, so a killed run never leaves an id reserved. Ids are taken from a range that is valid for every RMW
on Linux without port clashes; 0, everyone's default, is left out. A user who sets ``ROS_DOMAIN_ID`` chooses
the domain instead (``tether sim`` reports it), and the dynamics node refuses to share it with another run.
"""

from __future__ import annotations

import fcntl
import os
import random
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from tempfile import gettempdir

DOMAIN_ID_VARIABLE = "ROS_DOMAIN_ID"
RESERVABLE_DOMAIN_IDS = range(1, 102)
MAX_DOMAIN_ID = 232
"""The largest id Fast DDS accepts on Linux (its ports must stay below 65536)."""
DOMAIN_LOCK_DIR = Path(gettempdir()) / "tether_ros_domain_ids"


class DomainUnavailableError(RuntimeError):
    """No domain id could be reserved (all in use, or the lock directory cannot be written)."""


@dataclass(frozen=True)
class Domain:
    domain_id: int
    reserved: bool
    """True: reserved for this run from the pool; False: taken from ``ROS_DOMAIN_ID``."""

    def describe(self) -> str:
        if self.reserved:
            return f"ROS domain {self.domain_id} (reserved for this run; set {DOMAIN_ID_VARIABLE} to choose one)"
        return f"ROS domain {self.domain_id} (from {DOMAIN_ID_VARIABLE})"


@contextmanager
def reserved_domain_id(lock_dir: Path = DOMAIN_LOCK_DIR) -> Iterator[int]:
    """Hold an exclusive lock on one free ROS domain id for the duration of the block."""
    try:
        lock_dir.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise DomainUnavailableError(f"cannot create the domain lock directory {lock_dir}: {error}") from None
    candidates = list(RESERVABLE_DOMAIN_IDS)
    random.shuffle(candidates)
    for domain_id in candidates:
        try:
            lock_file = (lock_dir / f"{domain_id}.lock").open("w")
        except OSError as error:
            raise DomainUnavailableError(f"cannot write a lock file in {lock_dir}: {error}") from None
        try:
            fcntl.flock(lock_file, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            lock_file.close()
            continue
        try:
            yield domain_id
        finally:
            fcntl.flock(lock_file, fcntl.LOCK_UN)
            lock_file.close()
        return
    raise DomainUnavailableError(
        f"all ROS domain ids {RESERVABLE_DOMAIN_IDS.start}..{RESERVABLE_DOMAIN_IDS.stop - 1} are in use by other "
        f"runs; set {DOMAIN_ID_VARIABLE} to choose one"
    )


@contextmanager
def run_domain(environment: Mapping[str, str]) -> Iterator[Domain]:
    """The domain of one run: ``ROS_DOMAIN_ID`` if the environment sets it, else one reserved for the block."""
    chosen = environment.get(DOMAIN_ID_VARIABLE, "").strip()
    if chosen:
        if not chosen.isdigit() or int(chosen) > MAX_DOMAIN_ID:
            raise DomainUnavailableError(f"{DOMAIN_ID_VARIABLE}={chosen!r} is not a domain id (0 to {MAX_DOMAIN_ID})")
        yield Domain(int(chosen), reserved=False)
        return
    with reserved_domain_id() as domain_id:
        yield Domain(domain_id, reserved=True)


def environment_for(domain: Domain, environment: Mapping[str, str] | None = None) -> dict[str, str]:
    """A copy of ``environment`` (default ``os.environ``) that puts processes in ``domain``."""
    result = dict(os.environ if environment is None else environment)
    result[DOMAIN_ID_VARIABLE] = str(domain.domain_id)
    return result
