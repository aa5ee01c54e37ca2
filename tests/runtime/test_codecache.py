"""The plan-code cache: codegen's texts compiled once per machine, read back in later runs."""

from __future__ import annotations

import hashlib
import marshal
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from icarus.runtime import codecache

REPO = Path(__file__).resolve().parents[2]
TEXT = "def _factory(K0):\n    def entry(env):\n        return env * K0 + 1\n    return entry\n"
OTHER = "def _factory(K0):\n    def entry(env):\n        return env - K0\n    return entry\n"


@pytest.fixture
def cache(monkeypatch, tmp_path):
    """A fresh cache folder for this test, and a count of the texts compiled."""
    monkeypatch.setenv("ICARUS_CACHE_DIR", str(tmp_path / "cache"))
    compiled = []

    def counting(text, *args):
        compiled.append(text)
        return compile(text, *args)
    monkeypatch.setattr(codecache, "compile", counting, raising=False)
    codecache.reset()
    yield compiled
    codecache.reset()


def entries() -> list[Path]:
    return sorted(codecache.folder().glob("*.plan"))


def entry_of(text: str) -> Path:
    return codecache.folder() / f"{hashlib.sha256(text.encode()).hexdigest()}.plan"


def run(code, value=5):
    namespace: dict = {}
    exec(code, {"__builtins__": {}}, namespace)
    return namespace["_factory"](3)(value)


def test_a_text_is_compiled_once_then_read_back_as_the_same_code(cache):
    first = codecache.code_for(TEXT)
    assert cache == [TEXT] and len(entries()) == 1
    assert codecache.folder().name == f"plans-{sys.implementation.cache_tag}-o{sys.flags.optimize}"
    codecache.reset()                      # a later run: nothing in memory
    again = codecache.code_for(TEXT)
    assert cache == [TEXT]                 # read, not compiled
    assert marshal.dumps(again) == marshal.dumps(compile(TEXT, "<icarus plan>", "exec")) == marshal.dumps(first)
    assert run(again) == 16
    codecache.code_for(OTHER)
    assert cache == [TEXT, OTHER] and len(entries()) == 2


@pytest.mark.parametrize("damage", ["truncated", "payload byte", "another text's entry", "empty", "not an entry",
                                    "another bytecode version"])
def test_a_damaged_entry_is_compiled_afresh_and_written_again(cache, damage):
    codecache.code_for(TEXT)
    codecache.code_for(OTHER)
    mine, theirs = entry_of(TEXT), entry_of(OTHER)
    data = mine.read_bytes()
    mine.write_bytes({"truncated": data[:-7], "payload byte": data[:-1] + bytes([data[-1] ^ 1]),
                      "another text's entry": theirs.read_bytes(), "empty": b"",
                      "not an entry": b"import os\n" * 20,
                      "another bytecode version": b"icarus-plan 1 \x00\x00\r\n\n" + data[len(codecache.MAGIC):]}[damage])
    codecache.reset()
    assert run(codecache.code_for(TEXT)) == 16
    assert cache == [TEXT, OTHER, TEXT]    # compiled again
    assert mine.read_bytes() == data       # and the entry is sound again
    codecache.reset()
    codecache.code_for(TEXT)
    assert len(cache) == 3


@pytest.mark.parametrize("setting", ["off", "", "OFF", "0"])
def test_off_compiles_every_time_and_writes_nothing(monkeypatch, tmp_path, setting):
    monkeypatch.setenv("ICARUS_CACHE_DIR", setting)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    codecache.reset()
    try:
        assert codecache.folder() is None
        assert run(codecache.code_for(TEXT)) == 16
        assert list(tmp_path.iterdir()) == []
    finally:
        codecache.reset()


def test_without_the_variable_the_folder_is_under_xdg_cache_home(monkeypatch, tmp_path):
    monkeypatch.delenv("ICARUS_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    codecache.reset()
    try:
        codecache.code_for(TEXT)
        assert codecache.folder().parent == tmp_path / "icarus"
        assert len(entries()) == 1
    finally:
        codecache.reset()


def test_a_folder_that_cannot_be_made_means_compiling_as_before(monkeypatch, tmp_path):
    (tmp_path / "a-file").write_text("in the way\n")
    monkeypatch.setenv("ICARUS_CACHE_DIR", str(tmp_path / "a-file" / "cache"))
    codecache.reset()
    try:
        assert codecache.folder() is None
        assert run(codecache.code_for(TEXT)) == 16
    finally:
        codecache.reset()


def test_a_write_that_fails_stops_the_cache_for_the_process(cache):
    where = codecache.folder()
    shutil.rmtree(where)                   # gone after it was looked up: the write fails
    assert run(codecache.code_for(TEXT)) == 16
    assert codecache.folder() is None
    codecache.code_for(TEXT)
    assert cache == [TEXT, TEXT] and not where.exists()


@pytest.mark.skipif(not hasattr(os, "getuid"), reason="POSIX permissions")
def test_a_folder_others_may_write_is_not_read(cache):
    codecache.code_for(TEXT)
    where = codecache.folder()
    where.chmod(0o777)
    codecache.reset()
    assert codecache.folder() is None
    codecache.code_for(TEXT)
    assert cache == [TEXT, TEXT]           # compiled: the entry there is not trusted


def test_a_full_folder_loses_its_oldest_half_at_a_process_s_first_write(cache, monkeypatch):
    monkeypatch.setattr(codecache, "MAX_ENTRIES", 4)
    texts = [TEXT.replace("+ 1", f"+ {i}") for i in range(6)]
    for text in texts:
        codecache.code_for(text)           # (this process's first write found the folder empty)
    paths = entries()
    assert len(paths) == 6
    by_age = sorted(paths, key=lambda p: p.name)
    for age, path in enumerate(by_age):
        os.utime(path, (1_000_000 + age, 1_000_000 + age))
    codecache.reset()                      # the next process
    codecache.code_for(OTHER)
    assert set(entries()) == set(by_age[-2:]) | {entry_of(OTHER)}


def test_a_run_then_a_second_run_reading_the_cache_then_one_without_it_write_the_same_trace(tmp_path):
    def icarus_run(name: str, cache_dir: str) -> bytes:
        trace = tmp_path / f"{name}.jsonl"
        env = {**os.environ, "ICARUS_CACHE_DIR": cache_dir, "PYTHONPATH": str(REPO)}
        done = subprocess.run([sys.executable, "-m", "icarus", "run", str(REPO / "programs" / "driving.icr"),
                               "--cycles", "60", "--quiet", "--trace-json", str(trace), "--trace-beliefs"],
                              env=env, capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stderr
        return trace.read_bytes()

    cache_dir = tmp_path / "cache"
    first = icarus_run("first", str(cache_dir))
    written = {p: p.stat().st_mtime_ns for p in cache_dir.rglob("*.plan")}
    assert len(written) >= 5               # the driving agent generates functions within 60 cycles
    second = icarus_run("second", str(cache_dir))
    assert {p: p.stat().st_mtime_ns for p in cache_dir.rglob("*.plan")} == written   # read, none written
    assert second == first
    assert icarus_run("uncached", "off") == first
