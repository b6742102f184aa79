"""Shared fixtures: one render session (one GL context in one worker) for the whole test run."""

from __future__ import annotations

import pytest

from harness.session import Session


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--update-goldens",
        action="store_true",
        default=False,
        help="re-render golden/*.png from the manifest instead of comparing (look at each before committing)",
    )


@pytest.fixture(scope="session")
def session():
    with Session(timeout=120) as s:
        yield s


@pytest.fixture(scope="session")
def update_goldens(request) -> bool:
    return bool(request.config.getoption("--update-goldens"))
