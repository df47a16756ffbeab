# Shared fixtures of the Python API tests (ctest: python.api). The module comes from PYTHONPATH
# (build/python), the command from AREABENCH_CLI, the bundled files from AREABENCH_SOURCE_DIR.
import json
import os
import subprocess

import pytest

SOURCE = os.environ.get("AREABENCH_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("AREABENCH_CLI", os.path.join(SOURCE, "build", "cli", "areabench"))


def instance_file(name):
    return os.path.join(SOURCE, "instances", name)


def cli(*args, check=True):
    """Runs the areabench command; returns (exit code, stdout, stderr)."""
    p = subprocess.run([CLI, *args], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"areabench {' '.join(args)} exited {p.returncode}: {p.stderr}")
    return p.returncode, p.stdout, p.stderr


def cli_json(*args):
    return json.loads(cli(*args)[1])


@pytest.fixture(scope="session")
def mb06():
    import areabench
    return areabench.load_instance(instance_file("mb06-b5.json"))
