"""Every exception class the package defines is an OracError (src/orac/protocol/errors.py), and there is one
StoreError: a caller catches everything ORAC raises on purpose with one ``except``."""

from __future__ import annotations

import importlib
import inspect
import pkgutil

import orac
from orac.protocol.errors import OracError


def test_every_exception_of_the_package_is_an_orac_error() -> None:
    defined: dict[str, list[str]] = {}
    for info in pkgutil.walk_packages(orac.__path__, "orac."):
        if info.name.endswith("__main__"):
            continue
        module = importlib.import_module(info.name)
        for name, cls in inspect.getmembers(module, inspect.isclass):
            if issubclass(cls, BaseException) and cls.__module__ == info.name:
                defined.setdefault(name, []).append(info.name)
                assert issubclass(cls, OracError), f"{info.name}.{name} is not an OracError"
    assert len(defined["StoreError"]) == 1, defined["StoreError"]
    assert len(defined) >= 20, sorted(defined)
