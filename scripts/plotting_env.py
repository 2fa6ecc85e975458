"""Shared helper of the plotting scripts: make matplotlib importable.

Debian's python3-matplotlib lives under /usr/bin/python3; when the script runs under another python (a venv, a
pyenv shim) without matplotlib, it is re-run once there, with the same arguments.
"""
import os
import sys


def ensure_matplotlib():
    """True if matplotlib can be imported (possibly after re-executing under /usr/bin/python3)."""
    try:
        import matplotlib  # noqa: F401
        return True
    except ImportError:
        if os.path.exists("/usr/bin/python3") and sys.executable != "/usr/bin/python3" and not os.environ.get("SPH_PLOT_REEXEC"):
            os.environ["SPH_PLOT_REEXEC"] = "1"
            os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
        return False
