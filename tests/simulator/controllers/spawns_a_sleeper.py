"""Hangs with a child: starts `sleep 1000`, writes its pid to $SLEEPER_PID_FILE, sleeps."""

import os
import subprocess
import time
from pathlib import Path

TERMINALS = ("myCurVelocity",)


def control(s):
    sleeper = subprocess.Popen(["sleep", "1000"])
    Path(os.environ["SLEEPER_PID_FILE"]).write_text(str(sleeper.pid))
    time.sleep(1000)
    return s.myCurVelocity
