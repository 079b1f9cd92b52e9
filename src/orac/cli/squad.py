"""``orac squad``: make the keys, certificates, passwords and rules of a new squad.

``orac squad init DIR --boat ID ... --coach NAME ... [--analyst NAME ...] [--router NAME] [--host H ...]``
writes a squad directory (layout in :mod:`orac.protocol.security`); ``orac squad show DIR`` summarises one.
Certificates are made with the ``openssl`` command line (ECDSA P-256, X.509 v3); private keys and
passwords are written 0600 and never pass through a file with wider permissions.
"""

from __future__ import annotations

import argparse
import datetime as dt
import ipaddress
import os
import secrets
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path

from orac.protocol.errors import OracError
from orac.protocol.security import (
    SQUAD_FILE,
    USRPWD_FILE,
    Squad,
    SquadError,
    check_name,
    default_identities,
    rules_toml,
)

CA_DAYS = 3650
CERT_DAYS = 825


class OpensslError(OracError, RuntimeError):
    pass


def _openssl(*args: str, stdin: bytes | None = None) -> bytes:
    exe = shutil.which("openssl")
    if exe is None:
        raise OpensslError("openssl not found (Debian package `openssl`)")
    proc = subprocess.run([exe, *args], input=stdin, capture_output=True, check=False)
    if proc.returncode != 0:
        raise OpensslError(f"openssl {args[0]}: {proc.stderr.decode(errors='replace').strip()}")
    return proc.stdout


def _write_private(path: Path, data: bytes) -> None:
    """Write ``data`` to a new file created with mode 0600 (no moment with wider permissions)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    try:
        os.fchmod(fd, 0o600)
        os.write(fd, data)
    finally:
        os.close(fd)


def _new_key(path: Path) -> None:
    _write_private(path, _openssl("genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:P-256"))


def _san(name: str, hosts: Sequence[str]) -> str:
    entries = []
    for h in [name, "localhost", "127.0.0.1", "::1", *hosts]:
        try:
            ipaddress.ip_address(h)
            e = f"IP:{h}"
        except ValueError:
            e = f"DNS:{h}"
        if e not in entries:
            entries.append(e)
    return ",".join(entries)


def make_ca(ca_dir: Path, squad_name: str) -> None:
    key = ca_dir / "ca.key"
    _new_key(key)
    _openssl("req", "-x509", "-new", "-key", str(key), "-sha256", "-days", str(CA_DAYS),
             "-subj", f"/O=ORAC/CN=ORAC squad {squad_name} CA",
             "-addext", "basicConstraints=critical,CA:TRUE",
             "-addext", "keyUsage=critical,keyCertSign,cRLSign",
             "-out", str(ca_dir / "ca.pem"))


def make_identity(ca_dir: Path, id_dir: Path, name: str, hosts: Sequence[str]) -> None:
    """Key, CA-signed certificate (CN = ``name``, usable as TLS server and client) and password."""
    key = id_dir / "key.pem"
    _new_key(key)
    with tempfile.TemporaryDirectory() as tmp:
        csr = Path(tmp) / "id.csr"
        ext = Path(tmp) / "ext.cnf"
        ext.write_text(
            "basicConstraints=critical,CA:FALSE\n"
            "keyUsage=critical,digitalSignature\n"
            "extendedKeyUsage=serverAuth,clientAuth\n"
            f"subjectAltName={_san(name, hosts)}\n"
        )
        _openssl("req", "-new", "-key", str(key), "-subj", f"/O=ORAC/CN={name}", "-out", str(csr))
        _openssl("x509", "-req", "-in", str(csr), "-CA", str(ca_dir / "ca.pem"), "-CAkey", str(ca_dir / "ca.key"),
                 "-set_serial", str(secrets.randbits(63)), "-sha256", "-days", str(CERT_DAYS),
                 "-extfile", str(ext), "-out", str(id_dir / "cert.pem"))
    _write_private(id_dir / "password", (secrets.token_urlsafe(24) + "\n").encode())


def init_squad(directory: Path, *, boats: Sequence[str], coaches: Sequence[str], analysts: Sequence[str] = (),
               router: str | Sequence[str] = "shore", hosts: Sequence[str] = (), name: str | None = None,
               force: bool = False) -> Squad:
    """Write a new squad into ``directory`` and return it loaded; refuses an existing one unless ``force``.

    ``router`` names the squad's router identity, or several (the hops of a launch, a club and a
    federation: routers of one squad carry each other's ``orac/**``)."""
    if not boats:
        raise SquadError("a squad needs at least one --boat")
    if not coaches:
        raise SquadError("a squad needs at least one --coach")
    squad_name = name or directory.resolve().name
    routers = (router,) if isinstance(router, str) else tuple(router)
    identities = default_identities(boats, coaches, analysts, routers=routers)
    if (directory / SQUAD_FILE).exists() or (directory / "ca").exists():
        if not force:
            raise SquadError(f"{directory}: a squad is already there (use --force to replace it)")
        for sub in ("ca", "ids"):
            shutil.rmtree(directory / sub, ignore_errors=True)
        for f in (SQUAD_FILE, USRPWD_FILE):
            (directory / f).unlink(missing_ok=True)
    directory.mkdir(parents=True, exist_ok=True)
    ca_dir = directory / "ca"
    ca_dir.mkdir(mode=0o700)
    make_ca(ca_dir, squad_name)
    lines = []
    for ident in identities:
        id_dir = directory / "ids" / ident.name
        id_dir.mkdir(parents=True, mode=0o700)
        make_identity(ca_dir, id_dir, ident.name, hosts)
        lines.append(f"{ident.name}:{(id_dir / 'password').read_text().strip()}\n")
    _write_private(directory / USRPWD_FILE, "".join(lines).encode())
    (directory / SQUAD_FILE).write_text(rules_toml(squad_name, identities))
    return Squad.load(directory)


def _cert_summary(path: Path) -> str:
    if not path.is_file():
        return "certificate missing"
    out = _openssl("x509", "-in", str(path), "-noout", "-subject", "-enddate").decode()
    fields = dict(line.split("=", 1) for line in out.splitlines() if "=" in line)
    end = fields.get("notAfter", "?").strip()
    try:
        when = dt.datetime.strptime(end, "%b %d %H:%M:%S %Y %Z").date().isoformat()
    except ValueError:
        when = end
    return f"valid until {when}"


def show(directory: Path) -> str:
    squad = Squad.load(directory)
    ca = squad.ca_certificate
    lines = [f"squad {squad.name!r} in {directory}", f"  CA: {ca} ({_cert_summary(ca)})"]
    for ident in squad.identities.values():
        rights = []
        if ident.publish:
            rights.append("publishes " + ", ".join(f"orac/{b}/**" for b in ident.publish))
        if ident.subscribe:
            rights.append("receives " + ", ".join(ident.subscribe))
        cmds = {b: c for b, c in ident.commands.items() if c}
        if cmds:
            rights.append("commands " + "; ".join(f"{b}: {', '.join(c)}" for b, c in cmds.items()))
        if ident.role == "router":
            rights.append("listens; enforces the rules for every other identity")
        key = squad.private_key(ident.name)
        mode = f"key {oct(key.stat().st_mode & 0o777)}" if key.is_file() else "key missing"
        lines.append(f"  {ident.role:8s} {ident.name:16s} {_cert_summary(squad.certificate(ident.name))}, {mode}; "
                     + ("; ".join(rights) if rights else "no rights"))
    return "\n".join(lines)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="orac squad", description="keys, certificates and rules of a squad")
    sub = parser.add_subparsers(dest="action", required=True, metavar="ACTION")
    init = sub.add_parser("init", help="make a new squad directory")
    init.add_argument("directory", type=Path)
    init.add_argument("--boat", action="append", default=[], required=True, help="boat id; repeatable")
    init.add_argument("--coach", action="append", default=[], required=True,
                      help="coach (receives every boat, may command it); repeatable")
    init.add_argument("--analyst", action="append", default=[],
                      help="authenticated identity without rights (edit squad.toml to give some); repeatable")
    init.add_argument("--router", action="append", default=[],
                      help="name of a router identity (default shore); repeatable: launch, club, federation hops")
    init.add_argument("--host", action="append", default=[],
                      help="extra DNS name or IP put in every certificate (the address a listener is reached at)")
    init.add_argument("--name", default=None, help="squad name (default: the directory's name)")
    init.add_argument("--force", action="store_true", help="replace an existing squad in DIR")
    sh = sub.add_parser("show", help="summarise a squad directory")
    sh.add_argument("directory", type=Path)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(None if argv is None else list(argv))
    try:
        if args.action == "init":
            routers = args.router or ["shore"]
            for n in [*args.boat, *args.coach, *args.analyst, *routers]:
                check_name(n)
            init_squad(args.directory, boats=args.boat, coaches=args.coach, analysts=args.analyst,
                       router=routers, hosts=args.host, name=args.name, force=args.force)
            print(show(args.directory))
            print(f"keep {args.directory / 'ca' / 'ca.key'} offline; give each identity ca/ca.pem, its ids/<name>/ "
                  f"and (listening sides) {USRPWD_FILE} and {SQUAD_FILE}")
            return 0
        print(show(args.directory))
        return 0
    except (SquadError, OpensslError) as exc:
        print(f"orac squad: {exc}", file=sys.stderr)
        return 2
