"""A throwaway PostgreSQL cluster (Debian's ``postgresql``): initdb in a temporary directory, a Unix socket
there, no TCP, stopped and removed afterwards. PostgreSQL refuses to run as root: as root it runs as the
``postgres`` user the Debian package creates."""

from __future__ import annotations

import glob
import os
import shutil
import subprocess
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path


def _bindir() -> Path | None:
    found = sorted(glob.glob("/usr/lib/postgresql/*/bin/initdb"))
    return Path(found[-1]).parent if found else None


def available() -> str | None:
    """None if a cluster can be started here, else why not."""
    if _bindir() is None:
        return "Debian's postgresql is not installed (/usr/lib/postgresql/*/bin/initdb)"
    if os.geteuid() == 0 and shutil.which("runuser") is None:
        return "running as root without runuser"
    return None


@contextmanager
def cluster() -> Iterator[str]:
    """Start a cluster; yield its connection string."""
    bindir = _bindir()
    assert bindir is not None, available()
    base = Path(tempfile.mkdtemp(prefix="orac-pg-"))
    data, sock = base / "data", base / "sock"
    sock.mkdir()
    prefix: list[str] = []
    user = None
    if os.geteuid() == 0:
        shutil.chown(base, "postgres")
        shutil.chown(sock, "postgres")
        prefix = ["runuser", "-u", "postgres", "--"]
        user = "postgres"
    os.chmod(base, 0o755)

    def run(*cmd: str) -> None:
        r = subprocess.run([*prefix, *cmd], capture_output=True, text=True, timeout=120)
        if r.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)} failed:\n{r.stdout}\n{r.stderr}")

    run(str(bindir / "initdb"), "-D", str(data), "-A", "trust", "-U", user or "postgres", "--no-sync",
        "-E", "UTF8")  # fmt: skip
    opts = f"-c listen_addresses='' -c unix_socket_directories={sock} -c fsync=off -p 54329"
    run(str(bindir / "pg_ctl"), "-D", str(data), "-o", opts, "-w", "-t", "60", "-l", str(base / "log"), "start")
    try:
        run(str(bindir / "createdb"), "-h", str(sock), "-p", "54329", "-U", "postgres", "orac")
        yield f"postgresql://postgres@/orac?host={sock}&port=54329"
    finally:
        subprocess.run([*prefix, str(bindir / "pg_ctl"), "-D", str(data), "-m", "fast", "-w", "stop"],
                       capture_output=True, timeout=60)  # fmt: skip
        shutil.rmtree(base, ignore_errors=True)
