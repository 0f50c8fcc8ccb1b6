"""Where the tests find the lens library and the command-line polyc they compare against
(POLYC_BIN, default: the release tree's, as scripts/test.sh builds it)."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
LENSES = ROOT / "lenses"


@pytest.fixture(scope="session")
def polyc_bin():
    path = pathlib.Path(os.environ.get("POLYC_BIN", ROOT / "build/release/tools/polyc/polyc"))
    if not path.exists():
        pytest.fail(f"{path}: no polyc executable (build the release preset or set POLYC_BIN)")
    return path


@pytest.fixture(scope="session")
def run_cli(polyc_bin):
    def run(*args):
        done = subprocess.run([str(polyc_bin), *map(str, args)], capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        return done.stdout

    return run


@pytest.fixture(scope="session")
def tessar():
    import polyc

    return polyc.load_lens(LENSES / "brendel-tessar.lens")


@pytest.fixture(scope="session")
def polyflare_bin():
    path = pathlib.Path(os.environ.get("POLYFLARE_BIN", ROOT / "build/release/tools/polyflare/polyflare"))
    if not path.exists():
        pytest.fail(f"{path}: no polyflare executable (build the release preset or set POLYFLARE_BIN)")
    return path
