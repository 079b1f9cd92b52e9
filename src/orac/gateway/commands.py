"""Commands from shore to a boat: a fixed whitelist, typed arguments, one callback each.

The boat serves ``orac/<boat>/command/<name>`` with one Zenoh queryable. A command is accepted only if

- ``<name>`` is one of :data:`COMMANDS` (``start_session``, ``stop_session``, ``tare``, ``mark``) and the
  gateway registered a handler for it;
- the key is exactly ``orac/<boat>/command/<name>`` (no wildcard, no deeper segment, no selector
  parameters);
- the payload is empty or one JSON object of at most :data:`MAX_PAYLOAD` bytes whose keys are exactly
  that command's arguments, each of the declared type and within bounds (``tare``'s node must be one of
  the boat's configured nodes; ``mark``'s label is short printable text).

Then the handler is called with the validated keyword arguments and its dict is returned in the reply.
Every other query gets an error reply naming the reason. The handler table is fixed at construction and
nothing here interprets a payload as an object index, a node id or bytes to write: there is no path from
a command to an SDO write other than through a handler the gateway chose to register.

Who may send which command is enforced by Zenoh access control (src/orac/protocol/security.py): a query from an
identity without the right is dropped by the listening side before it reaches any queryable. The
requester's identity is not visible here: zenoh-python's ``Query`` carries ``key_expr``, ``parameters``,
``payload``, ``attachment`` and an optional, sender-declared (unauthenticated) ``source_info``; the
authenticated identity (certificate CN) is only on a ``Link`` (``session.info.links()``) and a query
cannot be tied to the link it arrived on. So the ACL is the enforcement point; the source id, when the
sender declares one, is only logged.

Replies are JSON: ``{"command": NAME, "status": "accepted", "result": {...}}`` (an ok reply) or
``{"command": NAME, "status": "refused", "reason": "..."}`` (an error reply).
"""

from __future__ import annotations

import json
import threading
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

import zenoh

from orac.protocol.errors import OracError
from orac.protocol.security import COMMAND_NAMES, acl_key

MAX_PAYLOAD = 1024
MAX_LABEL = 64
NO_REPLY = "no reply: not authorised for this command, or the boat is not reachable"


class CommandError(OracError, ValueError):
    """A refused command; the message is the reason sent back."""


@dataclass(frozen=True)
class Arg:
    """One argument of a command: its type and bounds."""

    type: type
    required: bool = True
    max_len: int = MAX_LABEL
    choices_from_nodes: bool = False  # value must be one of the boat's configured node names


#: The whitelist: command name -> its arguments. Fixed; a handler table may only cover these.
COMMANDS: dict[str, dict[str, Arg]] = {
    "start_session": {},
    "stop_session": {},
    "tare": {"node": Arg(str, choices_from_nodes=True)},
    "mark": {"label": Arg(str, max_len=MAX_LABEL)},
}
if tuple(COMMANDS) != COMMAND_NAMES:  # the ACL (security.py) and this table must name the same commands
    raise ImportError("orac.gateway.commands.COMMANDS and orac.protocol.security.COMMAND_NAMES disagree")


def parse_arguments(name: str, payload: bytes, nodes: Iterable[str]) -> dict[str, Any]:
    """The validated keyword arguments of command ``name`` from its payload, or :class:`CommandError`."""
    spec = COMMANDS.get(name)
    if spec is None:
        raise CommandError(f"unknown command {name!r}; accepted: {', '.join(COMMANDS)}")
    if len(payload) > MAX_PAYLOAD:
        raise CommandError(f"payload of {len(payload)} bytes exceeds {MAX_PAYLOAD}")
    if not payload.strip():
        raw: object = {}
    else:
        try:
            raw = json.loads(payload.decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError):
            raise CommandError("payload is not a JSON object") from None
    if not isinstance(raw, dict):
        raise CommandError("payload is not a JSON object")
    extra = sorted(set(raw) - set(spec))
    if extra:
        raise CommandError(f"{name} takes no argument(s) {extra}" + (f"; its arguments: {sorted(spec)}" if spec
                                                                     else ""))
    node_set = set(nodes)
    args: dict[str, Any] = {}
    for arg, a in spec.items():
        if arg not in raw:
            if a.required:
                raise CommandError(f"{name} needs argument {arg!r}")
            continue
        value = raw[arg]
        if type(value) is not a.type:  # exact: no bool-for-int, no coercion
            raise CommandError(f"{name}: {arg!r} must be {a.type.__name__}, not {type(value).__name__}")
        if isinstance(value, str):
            if not value or len(value) > a.max_len:
                raise CommandError(f"{name}: {arg!r} must be 1..{a.max_len} characters")
            if not value.isprintable():
                raise CommandError(f"{name}: {arg!r} must be printable text")
        if a.choices_from_nodes and value not in node_set:
            raise CommandError(f"{name}: no node {value!r} on this boat (nodes: {', '.join(sorted(node_set))})")
        args[arg] = value
    return args


Handler = Callable[..., dict[str, Any]]


class CommandServer:
    """Serve the whitelisted commands of ``boat`` on ``session``.

    ``handlers`` maps command names (a subset of :data:`COMMANDS`) to callables taking the validated
    arguments as keywords and returning a JSON-serialisable dict. ``nodes`` are the boat's configured node
    names (``tare`` accepts only these). Handlers run one at a time, on a Zenoh thread.
    """

    def __init__(self, session: zenoh.Session, boat: str, handlers: Mapping[str, Handler], *,
                 nodes: Iterable[str] = (), log: Callable[[str], None] | None = None) -> None:
        unknown = sorted(set(handlers) - set(COMMANDS))
        if unknown:
            raise ValueError(f"handlers for commands outside the whitelist: {unknown}")
        self.boat = boat
        self._handlers = dict(handlers)
        self._nodes = tuple(nodes)
        self._prefix = acl_key(boat, "command", "")
        self._lock = threading.Lock()  # one handler at a time
        self._count_lock = threading.Lock()
        self._log = log
        self.accepted = 0
        self.refused = 0
        self._queryable = session.declare_queryable(acl_key(boat, "command", "**"), self._on_query)

    def _on_query(self, query: zenoh.Query) -> None:
        key = str(query.key_expr)
        name = key[len(self._prefix):] if key.startswith(self._prefix) else key
        payload = query.payload.to_bytes() if query.payload is not None else b""
        try:
            reply = {"command": name, "status": "accepted", "result": self.execute(key, str(query.parameters),
                                                                                   payload)}
        except CommandError as exc:
            with self._count_lock:
                self.refused += 1
            self._note(f"command {key}: refused: {exc}", query)
            query.reply_err(json.dumps({"command": name, "status": "refused", "reason": str(exc)}))
            return
        with self._count_lock:
            self.accepted += 1
        self._note(f"command {key}: accepted", query)
        query.reply(key, json.dumps(reply, default=str))

    def execute(self, key: str, parameters: str, payload: bytes) -> dict[str, Any]:
        """Validate and run one command; its handler's result, or :class:`CommandError` with the reason."""
        if not key.startswith(self._prefix):
            raise CommandError(f"{key} is not a command key of boat {self.boat}")
        name = key[len(self._prefix):]
        if not name or "/" in name or any(c in name for c in "*$?#"):
            raise CommandError(f"{key}: one command per query, no wildcards or sub-keys")
        if parameters:
            raise CommandError("arguments go in the payload (JSON), not in selector parameters")
        handler = self._handlers.get(name)
        if handler is None and name in COMMANDS:
            raise CommandError(f"{name} is not available on this boat")
        args = parse_arguments(name, payload, self._nodes)
        if handler is None:  # unreachable: parse_arguments refuses every name outside COMMANDS
            raise CommandError(f"unknown command {name!r}")
        with self._lock:
            try:
                result = handler(**args)
            except CommandError:
                raise
            except Exception as exc:  # a handler's failure is reported, not raised into zenoh
                raise CommandError(f"{name} failed: {type(exc).__name__}: {exc}") from exc
        return dict(result)

    def _note(self, message: str, query: zenoh.Query) -> None:
        if self._log is None:
            return
        try:
            info = query.source_info
            src = f" (declared source {info.source_id.zid})" if info is not None else ""
        except Exception:  # source_info is unstable API
            src = ""
        self._log(message + src)

    def close(self) -> None:
        self._queryable.undeclare()


@dataclass(frozen=True)
class CommandResult:
    boat: str
    command: str
    accepted: bool
    reason: str = ""
    result: dict[str, Any] = field(default_factory=dict)


def send_command(session: zenoh.Session, boat: str, name: str, *, timeout_s: float = 5.0,
                 **args: Any) -> CommandResult:
    """Send command ``name`` with keyword ``args`` to ``boat``; wait up to ``timeout_s`` for its reply.

    No reply (an identity without the right is dropped silently by access control, or the boat is out of
    reach) is a refusal with reason :data:`NO_REPLY`.
    """
    if not name or any(c in name for c in "/*$?#"):
        raise ValueError(f"invalid command name {name!r}")
    replies = session.get(acl_key(boat, "command", name), payload=json.dumps(args), timeout=timeout_s)
    for reply in replies:
        ok = reply.ok
        body = (ok.payload if ok is not None else reply.err.payload).to_bytes()  # type: ignore[union-attr]
        try:
            data = json.loads(body)
        except (UnicodeDecodeError, json.JSONDecodeError):
            data = {}
        if not isinstance(data, dict):
            data = {}
        if ok is not None and data.get("status") == "accepted":
            result = data.get("result")
            return CommandResult(boat, name, True, result=result if isinstance(result, dict) else {})
        return CommandResult(boat, name, False, reason=str(data.get("reason", body.decode(errors="replace"))))
    return CommandResult(boat, name, False, reason=NO_REPLY)
