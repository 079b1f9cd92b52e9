"""``orac squad``: the files it writes, their permissions, the rules file and the ACL built from it."""

from __future__ import annotations

import json
import stat
import subprocess
from pathlib import Path

import pytest
import zenoh

from orac.cli import squad as squad_cmd
from orac.protocol.security import (
    COMMAND_NAMES,
    Squad,
    SquadError,
    apply_client_security,
    apply_server_security,
    client_acl,
    server_acl,
    tls_endpoint,
)
from tests.security.conftest import base_config


def mode(path: Path) -> int:
    return stat.S_IMODE(path.stat().st_mode)


def test_init_writes_ca_identities_passwords_and_rules(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    d = tmp_path / "club"
    assert squad_cmd.main(["init", str(d), "--boat", "A", "--boat", "B", "--coach", "kim", "--analyst", "lee",
                           "--host", "shore.local", "--host", "10.0.0.5"]) == 0
    assert "squad 'club'" in capsys.readouterr().out
    sq = Squad.load(d)
    assert {n: i.role for n, i in sq.identities.items()} == {"shore": "router", "A": "boat", "B": "boat",
                                                             "kim": "coach", "lee": "analyst"}
    assert mode(d / "ca" / "ca.key") == 0o600 and mode(d / "usrpwd.txt") == 0o600
    passwords = dict(line.split(":", 1) for line in (d / "usrpwd.txt").read_text().splitlines())
    assert set(passwords) == set(sq.identities)
    assert len(set(passwords.values())) == len(passwords)
    for name in sq.identities:
        assert mode(sq.private_key(name)) == 0o600
        assert mode(d / "ids" / name / "password") == 0o600
        assert passwords[name] == sq.password(name) and len(sq.password(name)) >= 32
        cert = str(sq.certificate(name))
        subprocess.run(["openssl", "verify", "-CAfile", str(sq.ca_certificate), cert], check=True,
                       capture_output=True)
        text = subprocess.run(["openssl", "x509", "-in", cert, "-noout", "-subject", "-ext", "subjectAltName"],
                              check=True, capture_output=True, text=True).stdout
        assert f"CN = {name}" in text or f"CN={name}" in text
        assert "DNS:shore.local" in text and "IP Address:10.0.0.5" in text and "IP Address:127.0.0.1" in text
    kim = sq.identity("kim")
    assert kim.subscribe == ("A", "B") and kim.commands == {"A": COMMAND_NAMES, "B": COMMAND_NAMES}
    lee = sq.identity("lee")
    assert lee.subscribe == () and lee.commands == {}
    assert squad_cmd.main(["show", str(d)]) == 0
    out = capsys.readouterr().out
    assert "analyst  lee" in out and "no rights" in out and "key 0o600" in out


def test_init_refuses_to_overwrite_unless_forced(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    d = tmp_path / "club"
    assert squad_cmd.main(["init", str(d), "--boat", "A", "--coach", "kim"]) == 0
    ca = (d / "ca" / "ca.pem").read_text()
    assert squad_cmd.main(["init", str(d), "--boat", "A", "--coach", "kim"]) == 2
    assert "already there" in capsys.readouterr().err
    assert (d / "ca" / "ca.pem").read_text() == ca
    assert squad_cmd.main(["init", str(d), "--boat", "B", "--coach", "kim", "--force"]) == 0
    assert (d / "ca" / "ca.pem").read_text() != ca
    assert Squad.load(d).boats == ["B"] and not (d / "ids" / "A").exists()


@pytest.mark.parametrize("argv", [
    ["--boat", "orac/**", "--coach", "kim"],
    ["--boat", "A", "--coach", "k*m"],
    ["--boat", "A", "--coach", "A"],
    ["--boat", "A", "--coach", "kim", "--analyst", "kim"],
])
def test_init_refuses_bad_names(tmp_path: Path, argv: list[str]) -> None:
    assert squad_cmd.main(["init", str(tmp_path / "x"), *argv]) == 2
    assert not (tmp_path / "x" / "squad.toml").exists()


def test_show_without_squad_fails(tmp_path: Path) -> None:
    assert squad_cmd.main(["show", str(tmp_path)]) == 2


@pytest.mark.parametrize(("rules", "message"), [
    ('[identity.A]\nrole = "boat"\npublish = ["B"]\n[identity.B]\nrole = "boat"\npublish = ["B"]\n',
     "own keys only"),
    ('[identity.A]\nrole = "boat"\npublish = ["A"]\n[identity.k]\nrole = "coach"\ncommands = {A = ["sdo_write"]}\n',
     "not in the whitelist"),
    ('[identity.A]\nrole = "boat"\npublish = ["A"]\n[identity.k]\nrole = "coach"\nsubscribe = ["C"]\n',
     "not a boat of this squad"),
    ('[identity.A]\nrole = "admin"\n', "role"),
    ('[identity.A]\nrole = "boat"\npublish = ["A"]\nsdo = true\n', "unknown keys"),
    ('[identity.A]\nrole = "boat"\npublish = ["A"]\n[identity.k]\nrole = "coach"\npublish = ["A"]\n', "only a boat"),
    ('[squad]\nname = "x"\n', r"no \[identity"),
])
def test_rules_file_is_validated(tmp_path: Path, rules: str, message: str) -> None:
    (tmp_path / "squad.toml").write_text(rules)
    with pytest.raises(SquadError, match=message):
        Squad.load(tmp_path)


def test_acl_has_one_subject_per_identity_with_rights(squad: Squad) -> None:
    acl = server_acl(squad)
    assert acl["enabled"] is True and acl["default_permission"] == "deny"
    subjects = {s["id"]: s for s in acl["subjects"]}
    assert "subject:analyst" not in subjects  # no rights, so default deny
    assert subjects["subject:coach"] == {"id": "subject:coach", "cert_common_names": ["coach"],
                                         "usernames": ["coach"]}
    rules = {r["id"]: r for r in acl["rules"]}
    assert rules["A:publish"]["key_exprs"] == ["orac/A/**"] and rules["A:publish"]["flows"] == ["ingress"]
    assert sorted(rules["coach:command"]["key_exprs"]) == sorted(
        f"orac/{b}/command/{c}" for b in ("A", "B") for c in COMMAND_NAMES)
    # a boat's local ACL lets queries in only on its own whitelisted command keys
    boat = {r["id"]: r for r in client_acl(squad, "A")["rules"]}
    assert boat["own-commands"]["key_exprs"] == [f"orac/A/command/{c}" for c in COMMAND_NAMES]
    assert client_acl(squad, "analyst")["rules"] == []


def test_configs_are_accepted_by_zenoh(squad: Squad) -> None:
    server = apply_server_security(base_config("router", listen=["tcp/127.0.0.1:7447"]), squad, "shore")
    assert json.loads(server.get_json("listen/endpoints")) == ["tls/127.0.0.1:7447"]
    assert json.loads(server.get_json("transport/link/tls/enable_mtls")) is True
    assert json.loads(server.get_json("transport/auth/usrpwd/dictionary_file")) == str(squad.usrpwd_file)
    client = apply_client_security(base_config("client", connect=["tcp/h:1"]), squad, "coach")
    assert json.loads(client.get_json("connect/endpoints")) == ["tls/h:1"]
    assert json.loads(client.get_json("transport/auth/usrpwd/user")) == "coach"
    assert json.loads(client.get_json("access_control/enabled")) is True
    assert isinstance(client, zenoh.Config)
    with pytest.raises(SquadError, match="only a router or a boat listens"):
        apply_server_security(base_config("peer"), squad, "coach")
    with pytest.raises(SquadError, match="not an identity"):
        apply_client_security(base_config("client"), squad, "mallory")


def test_tls_endpoint() -> None:
    assert tls_endpoint("tcp/1.2.3.4:7447") == "tls/1.2.3.4:7447"
    assert tls_endpoint("tls/[::1]:7447") == "tls/[::1]:7447"
    assert tls_endpoint("shore.local:7447") == "tls/shore.local:7447"
    with pytest.raises(SquadError):
        tls_endpoint("udp/1.2.3.4:7447")
