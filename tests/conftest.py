import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

_RECORDS: list[tuple[str, float, float, str]] = []


@pytest.fixture
def record():
    """record(case, error, limit, unit): asserts error < limit and keeps the
    figure for the verification table printed at the end of the run."""

    def check(case: str, error: float, limit: float, unit: str = "K"):
        _RECORDS.append((case, float(error), float(limit), unit))
        assert error < limit, f"{case}: error {error:.3e} {unit} >= limit {limit:.3e} {unit}"

    return check


def pytest_terminal_summary(terminalreporter):
    if not _RECORDS:
        return
    terminalreporter.section("verification: measured error / tolerance")
    for case, err, lim, unit in _RECORDS:
        terminalreporter.write_line(f"{case:<62} {err:10.3e} {unit:<4} (limit {lim:.1e})")
