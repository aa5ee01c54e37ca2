"""Suite-wide: the plan-code cache (icarus/runtime/codecache.py) of every run the tests make, in
this process and in the subprocesses they start, is a folder of this session's own, removed at the
end, never the user's ~/.cache."""

import os
import shutil
import tempfile

_CACHE = tempfile.mkdtemp(prefix="icarus-test-plan-cache-")
os.environ["ICARUS_CACHE_DIR"] = _CACHE


def pytest_unconfigure(config):
    shutil.rmtree(_CACHE, ignore_errors=True)
