"""The import-direction check (tools/check_layers.py, run by `make lint`): toy trees that break each rule are
rejected with file:line, importer and imported named; the package itself passes."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path
from types import ModuleType
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
TOOL = ROOT / "tools" / "check_layers.py"


def _checker() -> Any:
    spec = importlib.util.spec_from_file_location("check_layers", TOOL)
    assert spec is not None and spec.loader is not None
    module: ModuleType = importlib.util.module_from_spec(spec)
    sys.modules["check_layers"] = module  # dataclasses look their module up while the class is made
    spec.loader.exec_module(module)
    return module


def _tree(tmp_path: Path, files: dict[str, str]) -> Path:
    src = tmp_path / "src"
    for name in ("orac/__init__.py", "orac/repo.py", "orac/protocol/__init__.py", "orac/gateway/__init__.py",
                 "orac/sim/__init__.py", "orac/shore/__init__.py", "orac/cli/__init__.py"):
        (src / name).parent.mkdir(parents=True, exist_ok=True)
        (src / name).write_text("")
    for name, text in files.items():
        (src / name).parent.mkdir(parents=True, exist_ok=True)
        (src / name).write_text(text)
    return src


def _messages(src: Path) -> list[str]:
    return [str(v) for v in _checker().check(src)]


def test_a_clean_tree_passes(tmp_path: Path) -> None:
    src = _tree(tmp_path, {
        "orac/protocol/words.py": "from orac.repo import *\n",
        "orac/gateway/boat.py": "from orac.protocol import words\n",
        "orac/cli/main.py": "def gateway() -> None:\n    from orac.gateway import boat  # lazy: the command table\n",
    })
    assert _messages(src) == []


def test_a_sibling_import_hidden_in_a_function_is_rejected(tmp_path: Path) -> None:
    src = _tree(tmp_path, {
        "orac/sim/world.py": "",
        "orac/gateway/boat.py": '"""The boat."""\n\ndef run() -> None:\n    from orac.sim import world  # hidden\n',
    })
    (message,) = _messages(src)
    assert message.startswith(f"{src / 'orac' / 'gateway' / 'boat.py'}:4: ")
    assert "orac.gateway.boat imports orac.sim.world" in message
    assert "siblings" in message


def test_an_import_upwards_is_rejected(tmp_path: Path) -> None:
    src = _tree(tmp_path, {
        "orac/shore/store.py": "",
        "orac/protocol/words.py": "import os\nfrom orac.shore.store import *\n",
    })
    (message,) = _messages(src)
    assert f"{src / 'orac' / 'protocol' / 'words.py'}:2: orac.protocol.words imports orac.shore.store" in message
    assert "layer orac.protocol is below layer orac.shore" in message


def test_an_import_by_name_counts(tmp_path: Path) -> None:
    src = _tree(tmp_path, {
        "orac/cli/main.py": "",
        "orac/shore/report.py": 'import importlib\n\nmain = importlib.import_module("orac.cli.main")\n',
    })
    (message,) = _messages(src)
    assert f"{src / 'orac' / 'shore' / 'report.py'}:3: orac.shore.report imports orac.cli.main" in message


def test_a_circle_in_one_layer_is_rejected(tmp_path: Path) -> None:
    src = _tree(tmp_path, {
        "orac/shore/store.py": "from orac.shore import catalog\n",
        "orac/shore/catalog.py": "def seal() -> None:\n    from . import store  # hidden\n",
    })
    messages = _messages(src)
    assert len(messages) == 2
    assert any(m.startswith(f"{src / 'orac' / 'shore' / 'store.py'}:1: orac.shore.store imports orac.shore.catalog")
               for m in messages)
    assert any(m.startswith(f"{src / 'orac' / 'shore' / 'catalog.py'}:2: orac.shore.catalog imports orac.shore.store")
               for m in messages)
    assert all("import circle orac.shore.catalog -> orac.shore.store -> orac.shore.catalog" in m for m in messages)


def test_an_import_in_a_function_says_why(tmp_path: Path) -> None:
    src = _tree(tmp_path, {
        "orac/shore/plot.py": ("def plot() -> None:\n    import matplotlib  # optional: the plot only\n\n\n"
                               "def table() -> None:\n    # only here\n    import json\n    import csv\n\n\n"
                               "def text() -> None:\n    import textwrap\n"),
    })
    (message,) = _messages(src)
    assert message.startswith(f"{src / 'orac' / 'shore' / 'plot.py'}:12: orac.shore.plot imports textwrap: ")
    assert "an import inside a function says why it is not at the top" in message


def test_the_command_line_names_each_violation(tmp_path: Path) -> None:
    src = _tree(tmp_path, {"orac/sim/world.py": "", "orac/gateway/boat.py": "import orac.sim.world\n"})
    r = subprocess.run([sys.executable, str(TOOL), str(src)], capture_output=True, text=True, check=False)
    assert r.returncode == 1
    assert "orac/gateway/boat.py:1: orac.gateway.boat imports orac.sim.world" in r.stdout
    assert "lowest first: orac.repo < orac.protocol <" in r.stderr


def test_the_package_itself_passes() -> None:
    r = subprocess.run([sys.executable, str(TOOL)], capture_output=True, text=True, check=False, cwd=ROOT)
    assert r.returncode == 0, r.stdout + r.stderr
