"""Build hook: ship the repository's ``programs/`` inside the ``icarus`` package as ``icarus/programs/``.

Everything else is declared in pyproject.toml. The programs live at the top of the checkout (where
the docs and tests name them, ``programs/driving.icr``); a wheel or a non-editable install copies
every file below ``programs/`` into the built package, so ``icarus run driving`` finds them
anywhere (:mod:`icarus.shipped`). Editable installs read the checkout's ``programs/`` directly.
"""

from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = Path(__file__).resolve().parent


def shipped_program_files() -> list[Path]:
    """Every file below programs/ (relative to it), without editor or cache debris."""
    root = HERE / "programs"
    return sorted(p.relative_to(root) for p in root.rglob("*")
                  if p.is_file() and not any(part.startswith(".") or part == "__pycache__" for part in p.parts))


class BuildWithPrograms(build_py):
    """build_py, plus a copy of programs/ at icarus/programs/ in the build tree."""

    def run(self) -> None:
        super().run()
        if getattr(self, "editable_mode", False):
            return
        for relative in shipped_program_files():
            target = Path(self.build_lib) / "icarus" / "programs" / relative
            self.mkpath(str(target.parent))
            self.copy_file(str(HERE / "programs" / relative), str(target))

    def get_outputs(self, include_bytecode=True):
        outputs = super().get_outputs(include_bytecode)
        if getattr(self, "editable_mode", False):
            return outputs
        return outputs + [str(Path(self.build_lib) / "icarus" / "programs" / r) for r in shipped_program_files()]


setup(cmdclass={"build_py": BuildWithPrograms})
