import os
import pathlib
import sys

# The built package (BUILD/python) comes first; ctest sets PYTHONPATH, this covers a manual run.
build = pathlib.Path(__file__).resolve().parents[2] / "build" / "python"
if "PYTHONPATH" not in os.environ and build.exists():
    sys.path.insert(0, str(build))
