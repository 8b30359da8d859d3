"""docs/python.md's API reference is the docstrings; the type stubs name every public item;
the example script runs."""

import ast
import inspect
import os
import subprocess
import sys
from pathlib import Path

import sarasim
from conftest import HAVE_PANDAS, REPO, needs_pandas

TOOLS = Path(__file__).resolve().parents[1] / "tools"
STUB = Path(sarasim.__file__).parent / "_sarasim.pyi"


def test_docs_python_md_is_generated_from_the_docstrings():
    sys.path.insert(0, str(TOOLS))
    try:
        import api_docs
    finally:
        sys.path.pop(0)
    assert api_docs.current() == api_docs.api().strip("\n"), (
        "docs/python.md is out of date: python crates/sarasim-py/tools/api_docs.py --write"
    )


def test_every_public_item_has_a_docstring():
    for name in sarasim.__all__:
        obj = getattr(sarasim, name)
        if name == "__version__":
            continue
        assert inspect.getdoc(obj), name
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            for m, v in vars(obj).items():
                if not m.startswith("_"):
                    assert inspect.getdoc(v), f"{name}.{m}"


def test_stubs_declare_what_the_module_has():
    tree = ast.parse(STUB.read_text())
    funcs = {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}
    classes = {n.name: n for n in tree.body if isinstance(n, ast.ClassDef)}
    compiled = sarasim._sarasim
    for name in ["load", "montecarlo", "sweep", "validate"]:
        assert name in funcs, name
        stub = next(n for n in tree.body if isinstance(n, ast.FunctionDef) and n.name == name)
        stub_args = [a.arg for a in stub.args.args + stub.args.kwonlyargs]
        real = list(inspect.signature(getattr(compiled, name)).parameters)
        assert stub_args == real, name
    for name in ["Scenario", "Mission", "MonteCarlo", "Sweep"]:
        declared = {n.name for n in classes[name].body if isinstance(n, ast.FunctionDef)}
        public = {m for m in vars(getattr(compiled, name)) if not m.startswith("_")}
        assert declared == public, name
    assert (Path(sarasim.__file__).parent / "py.typed").is_file()


@needs_pandas
def test_example_script_runs_and_draws_its_plots(tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg")
    done = subprocess.run(
        [sys.executable, "examples/python/sara_mission.py", str(tmp_path)],
        cwd=REPO, env=env, capture_output=True, text=True,
    )
    assert done.returncode == 0, done.stderr
    assert "splashdown at" in done.stdout and "runs ok" in done.stdout
    for name in ["descent.png", "offset_sweep.png"]:
        assert (tmp_path / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def python_blocks(path):
    text = (REPO / path).read_text()
    blocks = text.split("```python\n")[1:]
    return [b.split("```", 1)[0] for b in blocks]


@needs_pandas
def test_python_examples_of_the_readme_and_docs_run(tmp_path, monkeypatch):
    blocks = python_blocks("README.md") + python_blocks("docs/python.md")
    assert len(blocks) >= 2
    monkeypatch.chdir(tmp_path)  # what the examples write lands here
    for code in blocks:
        code = code.replace('"scenarios/', f'"{REPO}/scenarios/')
        scope = {}
        exec(compile(code, "<doc example>", "exec"), scope)
        assert "sarasim" in scope
