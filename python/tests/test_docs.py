"""The examples of docs/python.md and examples/python/ run."""

from __future__ import annotations

import os
import re
import subprocess
import sys

from conftest import ROOT


def test_the_python_guide_examples_run(capsys):
    text = (ROOT / "docs" / "python.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert len(blocks) >= 5
    namespace: dict = {}
    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        for code in blocks:
            exec(compile(code, "docs/python.md", "exec"), namespace)
    finally:
        os.chdir(cwd)
    out = capsys.readouterr().out
    assert "<string>:3" in out and "70 93 1 [2, 5, 7, 9]" in out


def test_the_readme_python_example_runs():
    text = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert len(blocks) == 1
    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        namespace: dict = {}
        exec(compile(blocks[0], "README.md", "exec"), namespace)
    finally:
        os.chdir(cwd)
    assert namespace["score"].resiliency_score < 1


def test_the_tabular_example_learns_and_is_scored_exactly():
    done = subprocess.run(
        [sys.executable, "examples/python/train_museum.py", "--steps", "400", "--envs", "64"],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    assert "learned paths: exact RS" in done.stdout
    rs = float(re.search(r"exact RS ([0-9.]+) \(E\[T\]", done.stdout).group(1))
    assert 0 < rs < 1


def test_every_public_name_has_a_docstring():
    import inspect

    import rmures
    import rmures.pettingzoo

    missing = []
    for module in (rmures, rmures.pettingzoo):
        for name in module.__all__:
            obj = getattr(module, name)
            if not (inspect.isclass(obj) or inspect.isroutine(obj)):
                continue
            if not (obj.__doc__ or "").strip():
                missing.append(f"{module.__name__}.{name}")
            if inspect.isclass(obj) and not issubclass(obj, BaseException):
                for attr, member in vars(obj).items():
                    if attr.startswith("_") or not (callable(member) or isinstance(member, property)):
                        continue
                    if not (getattr(member, "__doc__", None) or "").strip():
                        missing.append(f"{module.__name__}.{name}.{attr}")
    assert not missing, missing
