"""Run the podsim command as a user does: a real subprocess of this Python."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path


def podsim(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "podsim", *args], capture_output=True,
                          text=True, cwd=cwd, timeout=300, check=False)
