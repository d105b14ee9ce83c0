"""ROS domains for runs: one free id per run, ROS_DOMAIN_ID honoured, a taken domain refused."""

from __future__ import annotations

from contextlib import ExitStack
from pathlib import Path

import pytest

from tether_ros.runner.domains import (
    RESERVABLE_DOMAIN_IDS,
    DomainUnavailableError,
    reserved_domain_id,
    run_domain,
)


def test_concurrent_runs_are_given_different_free_domains(tmp_path: Path) -> None:
    with run_domain({}, tmp_path) as first, run_domain({}, tmp_path) as second:
        assert first.reserved
        assert second.reserved
        assert first.domain_id != second.domain_id
        assert first.domain_id in RESERVABLE_DOMAIN_IDS


def test_a_domain_set_in_the_environment_is_used_and_described_as_chosen(tmp_path: Path) -> None:
    with run_domain({"ROS_DOMAIN_ID": "7"}, tmp_path) as domain:
        assert domain.domain_id == 7
        assert not domain.reserved
        assert domain.describe() == "ROS domain 7 (from ROS_DOMAIN_ID)"


def test_a_second_run_asked_into_a_domain_in_use_is_refused_with_the_holder_named(tmp_path: Path) -> None:
    taken = r"ROS domain 7 \(ROS_DOMAIN_ID\) is in use .* pid \d+"
    with run_domain({"ROS_DOMAIN_ID": "7"}, tmp_path):  # noqa: SIM117 (the first run holds it meanwhile)
        with pytest.raises(DomainUnavailableError, match=taken), run_domain({"ROS_DOMAIN_ID": "7"}, tmp_path):
            pass
    with run_domain({"ROS_DOMAIN_ID": "7"}, tmp_path) as again:  # released with the first run
        assert again.domain_id == 7


def test_a_run_never_picks_a_domain_that_a_test_or_a_chosen_run_holds(tmp_path: Path) -> None:
    with ExitStack() as stack:
        held = {stack.enter_context(reserved_domain_id(tmp_path)) for _ in range(len(RESERVABLE_DOMAIN_IDS) - 2)}
        chosen, free = sorted(set(RESERVABLE_DOMAIN_IDS) - held)
        stack.enter_context(run_domain({"ROS_DOMAIN_ID": str(chosen)}, tmp_path))
        with run_domain({}, tmp_path) as domain:
            assert domain.domain_id == free
            everything_taken = r"all ROS domain ids 1\.\.101 are in use"
            with pytest.raises(DomainUnavailableError, match=everything_taken), run_domain({}, tmp_path):
                pass


@pytest.mark.parametrize("value", ["x", "-1", "233", "1.5"])
def test_a_domain_id_that_is_not_one_is_refused(tmp_path: Path, value: str) -> None:
    not_an_id = f"ROS_DOMAIN_ID='{value}' is not a domain id"
    with pytest.raises(DomainUnavailableError, match=not_an_id), run_domain({"ROS_DOMAIN_ID": value}, tmp_path):
        pass


def test_a_domain_just_left_is_the_last_one_taken_again(tmp_path: Path) -> None:
    with reserved_domain_id(tmp_path) as first:
        pass
    taken = []
    with ExitStack() as stack:
        for _ in range(len(RESERVABLE_DOMAIN_IDS)):
            taken.append(stack.enter_context(reserved_domain_id(tmp_path)))
    assert taken[-1] == first
    assert sorted(taken) == list(RESERVABLE_DOMAIN_IDS)
