"""Shared fixtures: the `camp` binary, so that tests can check Python against the CLI."""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
SCENARIOS = ROOT / "scenarios"


def _binary() -> pathlib.Path:
    """The CLI: $CAMP_BIN, else the workspace's release build, else its debug build."""
    if "CAMP_BIN" in os.environ:
        return pathlib.Path(os.environ["CAMP_BIN"])
    for profile in ("release", "debug"):
        path = ROOT / "target" / profile / "camp"
        if path.exists():
            return path
    pytest.fail("no camp binary: build it with `cargo build -p camp` or set CAMP_BIN")


class Cli:
    """Runs `camp ARGS...` and returns its stdout, parsed as JSON when asked."""

    def __init__(self, binary: pathlib.Path):
        self.binary = binary

    def run(self, *args: str, check: bool = True) -> subprocess.CompletedProcess:
        done = subprocess.run(
            [str(self.binary), *map(str, args)], capture_output=True, text=True, cwd=ROOT
        )
        if check and done.returncode != 0:
            raise AssertionError(f"camp {' '.join(map(str, args))}: {done.stderr}")
        return done

    def json(self, *args: str) -> dict:
        return json.loads(self.run(*args, "--json").stdout)


@pytest.fixture(scope="session")
def cli() -> Cli:
    return Cli(_binary())


@pytest.fixture(scope="session")
def scenarios() -> pathlib.Path:
    return SCENARIOS
