"""Run the podsim command as a user does: a real subprocess of this Python."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

#: Messages wrap at the terminal width (80 columns without a terminal); a wide one keeps a
#: message that names a long temporary path on one line, whichever test process runs it.
ENV = {**os.environ, "COLUMNS": "200"}


def podsim(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "podsim", *args], capture_output=True,
                          text=True, cwd=cwd, timeout=300, check=False, env=ENV)
