"""Start-up: ``import hingeless`` (and so ``hingeless --help``) loads none of the heavy
modules that only some commands use (issue 22, start-up ≤ 0.4 s; the time itself is measured
by benchmarks/startup.py, never by a test). Each is imported where it is used."""

import json
import subprocess
import sys

HEAVY = ("scipy.linalg", "scipy.optimize", "scipy.integrate", "matplotlib", "xarray", "dask",
         "pandas", "h5netcdf")


def _loaded_after(statement: str) -> list[str]:
    code = (f"import sys; {statement}; import json; "
            f"print(json.dumps(sorted(m for m in {HEAVY!r} if m in sys.modules)))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True)
    return json.loads(done.stdout)


def test_import_loads_no_heavy_module():
    assert _loaded_after("import hingeless") == []


def test_the_command_line_app_loads_no_heavy_module():
    assert _loaded_after("from hingeless.interfaces.cli import app") == []
