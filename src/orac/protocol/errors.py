"""The project's exceptions share one root, :class:`OracError`, so a caller can catch everything ORAC raises
on purpose (and nothing it did not mean to) with one ``except``. Each part keeps its own class beneath it
(``orac.gateway.config.ConfigError``, ``orac.gateway.session.GatewayError``, ``orac.protocol.model.ProtocolError`` ...);
the ones several parts share live here. ``protocol`` is the one package every part may import."""

from __future__ import annotations


class OracError(Exception):
    """The root of every exception ORAC raises on purpose."""


class CalibrationError(OracError, ValueError):
    """A calibration cannot be fitted or applied: the record, the rig or the fit is wrong (the message says
    which and why). One class for every instrument (``orac calibrate``, the instruments' configuration)."""
