"""Tests of the ``descriptor`` command (``descriptor.cli.main``), run in-process.

Reference values: the JSON document must equal ``structure_report(sys).to_dict()`` of the
same model (the report functions are tested in test_analysis.py); malformed files must
give exactly one line on standard error and exit code 2.
"""

import importlib.metadata
import json
import os
import subprocess
import sys as _sys
from pathlib import Path

import numpy as np
import pytest

import descriptor as ds
from descriptor import cli
from descriptor.io import list_examples, load_example, save_model

FORMATS = [".npz", ".mat", ".json"]


def run(capsys, *argv):
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("ext", FORMATS)
def test_analyze_file_json(tmp_path, capsys, ext):
    sys = load_example("hidden-modes")
    path = tmp_path / f"model{ext}"
    save_model(sys, path)
    code, out, err = run(capsys, "analyze", str(path), "--json")
    assert code == 0 and err == ""
    doc = json.loads(out)
    want = json.loads(json.dumps(ds.structure_report(sys).to_dict()))
    assert doc["model"] == {"source": str(path), "name": "hidden-modes"}
    for key in ("structure", "controllability", "observability", "zeros", "infinite_poles"):
        assert doc[key] == want[key], key


def test_analyze_text(tmp_path, capsys):
    path = tmp_path / "m.json"
    save_model(load_example("differentiator"), path)
    code, out, err = run(capsys, "analyze", str(path))
    assert code == 0 and err == ""
    for needle in (
        "Descriptor system: 2 states",
        "index 2",
        "transfer matrix proper: no",
        "C-controllable: yes",
        "Zeros",
    ):
        assert needle in out


@pytest.mark.parametrize("name", sorted(list_examples()))
def test_examples(capsys, name):
    code, out, _ = run(capsys, "analyze", "--example", name, "--json")
    assert code == 0
    doc = json.loads(out)
    assert doc["model"]["source"] == f"example:{name}"
    assert doc == json.loads(
        json.dumps({"model": doc["model"], **ds.structure_report(load_example(name)).to_dict()})
    )


def test_list_examples(capsys):
    code, out, _ = run(capsys, "analyze", "--list-examples")
    assert code == 0
    for name in list_examples():
        assert name in out
    code, out, _ = run(capsys, "analyze", "--list-examples", "--json")
    assert json.loads(out) == list_examples()


def test_tolerances_are_passed(capsys):
    code, out, _ = run(capsys, "analyze", "--example", "rlc", "--json", "--atol", "1e-6")
    assert code == 0
    doc = json.loads(out)
    assert doc["controllability"]["tol"] == 1e-6 == doc["structure"]["tol"]


def _bad_models(tmp):
    def js(name, text):
        p = tmp / name
        p.write_text(text)
        return str(p)

    garbage = tmp / "garbage.npz"
    garbage.write_bytes(b"not an archive")
    mat = tmp / "garbage.mat"
    mat.write_bytes(b"\x00" * 200)
    return {
        "missing A": js("a.json", '{"B": [[1]], "C": [[1]]}'),
        "wrong shapes": js("b.json", '{"A": [[1, 0], [0, 1]], "B": [[1]], "C": [[1, 0]]}'),
        "NaN": js("c.json", '{"A": [[NaN]], "B": [[1]], "C": [[1]]}'),
        "not a model": js("d.json", "[1, 2, 3]"),
        "invalid JSON": js("e.json", "{"),
        "unreadable npz": str(garbage),
        "unreadable mat": str(mat),
        "unknown extension": js("f.csv", "1,2"),
        "missing file": str(tmp / "nothing.json"),
    }


def test_malformed_files_give_one_line_and_exit_code_2(tmp_path, capsys):
    for kind, path in _bad_models(tmp_path).items():
        code, out, err = run(capsys, "analyze", path)
        assert code == 2, kind
        assert out == "", kind
        lines = err.strip().splitlines()
        assert len(lines) == 1, f"{kind}: {err!r}"
        assert lines[0].startswith("descriptor analyze: error: ") and path in lines[0], kind
        assert "Traceback" not in err
        code, out, err = run(capsys, "analyze", path, "--json")
        assert code == 2 and out == "" and len(err.strip().splitlines()) == 1, kind


def test_bad_tolerance_gives_one_line(capsys):
    code, out, err = run(capsys, "analyze", "--example", "rlc", "--atol", "-1")
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and "atol" in err


def test_usage_errors_exit_2(capsys):
    for argv in (
        ["analyze"],
        ["analyze", "--example", "nope"],
        [],
        ["analyze", "m.json", "--example", "rlc"],
    ):
        with pytest.raises(SystemExit) as info:
            cli.main(argv)
        assert info.value.code == 2
        capsys.readouterr()


def test_a_new_subcommand_registers_in_a_few_lines(monkeypatch, capsys):
    """The pattern of the module docstring: a register function appended to SUBCOMMANDS."""

    def register_hello(subparsers):
        p = subparsers.add_parser("hello", help="say hello")
        p.add_argument("--name", default="world")
        p.set_defaults(func=lambda args: print(f"hello {args.name}") or 0)

    monkeypatch.setattr(cli, "SUBCOMMANDS", [*cli.SUBCOMMANDS, register_hello])
    code, out, _ = run(capsys, "hello", "--name", "descriptor")
    assert code == 0 and out == "hello descriptor\n"
    code, _, _ = run(capsys, "analyze", "--list-examples")
    assert code == 0


def _entry_point(name, value):
    return importlib.metadata.EntryPoint(name=name, value=value, group=cli.ENTRY_POINT_GROUP)


@pytest.fixture
def plugins(monkeypatch, tmp_path):
    """Install fake entry points: ``plugins(hello="module:function", ...)``; a module
    ``hello_plugin`` with a working ``register`` and a failing ``broken`` is importable."""
    (tmp_path / "hello_plugin.py").write_text(
        "def register(subparsers):\n"
        "    p = subparsers.add_parser('hello', help='say hello')\n"
        "    p.add_argument('--name', default='world')\n"
        "    p.set_defaults(func=lambda args: print(f'hello {args.name}') or 0)\n"
        "\n"
        "def broken(subparsers):\n"
        "    raise RuntimeError('the plugin is broken')\n"
    )
    monkeypatch.syspath_prepend(str(tmp_path))

    def install(**eps):
        found = [_entry_point(name, value) for name, value in eps.items()]
        monkeypatch.setattr(cli, "_entry_points", lambda: found)

    return install


def test_a_subcommand_registers_through_an_entry_point(plugins, capsys):
    plugins(hello="hello_plugin:register")
    assert list(cli.plugin_commands()) == ["hello"]
    code, out, err = run(capsys, "hello", "--name", "plugin")
    assert code == 0 and out == "hello plugin\n" and err == ""
    with pytest.raises(SystemExit) as info:
        cli.main(["--help"])
    assert info.value.code == 0
    out, _ = capsys.readouterr()
    assert "hello" in out and "analyze" in out


def test_plugins_are_imported_only_when_their_subcommand_runs(plugins, capsys):
    """A plugin that cannot be imported does not disturb the other subcommands."""
    plugins(nothing="no_such_module_anywhere:register")
    code, out, err = run(capsys, "analyze", "--list-examples")
    assert code == 0 and err == ""
    with pytest.raises(SystemExit):
        cli.main(["--help"])
    out, _ = capsys.readouterr()
    assert "nothing" in out and "no_such_module_anywhere" in out


@pytest.mark.parametrize(
    "value, needle",
    [
        ("no_such_module_anywhere:register", "ModuleNotFoundError"),
        ("hello_plugin:no_such_function", "AttributeError"),
        ("hello_plugin:broken", "RuntimeError: the plugin is broken"),
    ],
)
def test_a_broken_plugin_gives_one_line_and_exit_code_1(plugins, capsys, value, needle):
    plugins(study=value)
    for argv in (["study"], ["study", "--quick", "--out", "x"]):
        code, out, err = run(capsys, *argv)
        assert code == 1 and out == ""
        lines = err.strip().splitlines()
        assert len(lines) == 1, err
        assert lines[0].startswith("descriptor study: error: cannot load this subcommand")
        assert f"study = {value}" in lines[0] and needle in lines[0]
        assert "Traceback" not in err


def test_an_unknown_subcommand_gives_one_line_and_exit_code_2(plugins, capsys):
    plugins()
    code, out, err = run(capsys, "study", "--quick")
    assert code == 2 and out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "unknown command 'study'" in lines[0]
    assert cli.ENTRY_POINT_GROUP in lines[0]


def test_a_plugin_does_not_replace_a_builtin_subcommand(plugins, capsys):
    plugins(analyze="no_such_module_anywhere:register")
    code, out, err = run(capsys, "analyze", "--list-examples")
    assert code == 0 and err == "" and "rlc" in out


def _declared_entry_points():
    tomllib = pytest.importorskip("tomllib")  # Python >= 3.11
    root = Path(__file__).resolve().parents[2]
    with open(root / "pyproject.toml", "rb") as f:
        project = tomllib.load(f)["project"]
    return project.get("entry-points", {}).get(cli.ENTRY_POINT_GROUP, {})


def test_the_declared_study_plugin_builds_its_parser(monkeypatch, capsys):
    """The entry point of pyproject.toml (what ``pip install`` records) loads and builds
    ``descriptor study``: its help lists the study's options."""
    declared = _declared_entry_points()
    assert "study" in declared
    found = [_entry_point(name, value) for name, value in declared.items()]
    monkeypatch.setattr(cli, "_entry_points", lambda: found)
    with pytest.raises(SystemExit) as info:
        cli.main(["study", "--help"])
    assert info.value.code == 0
    out, err = capsys.readouterr()
    for option in ("--quick", "--out", "--samples", "--scheduler", "--seed", "--no-progress"):
        assert option in out
    with pytest.raises(SystemExit) as info:
        cli.main(["study", "--samples", "many"])
    assert info.value.code == 2
    assert "--samples" in capsys.readouterr().err


def test_the_installed_metadata_declares_the_plugins():
    """The installed distribution (``pip install -e .``) has the entry points of
    pyproject.toml; an environment installed before they were declared must be
    reinstalled for ``descriptor study`` to exist."""
    try:
        dist = importlib.metadata.distribution("descriptor-toolbox")
    except importlib.metadata.PackageNotFoundError:
        pytest.skip("descriptor-toolbox is not installed (run from a source tree)")
    installed = {ep.name: ep.value for ep in dist.entry_points.select(group=cli.ENTRY_POINT_GROUP)}
    if not installed:
        pytest.skip("the installed metadata predates the entry points: pip install -e .")
    assert installed == _declared_entry_points()


def test_console_script_subprocess(tmp_path):
    """The real process: a malformed file prints one line on stderr, exit code 2, and a
    good model prints parseable JSON."""
    bad = tmp_path / "bad.json"
    bad.write_text('{"A": [[1, 2]], "B": [[1]], "C": [[1]]}')
    proc = subprocess.run(
        [_sys.executable, "-m", "descriptor.cli", "analyze", str(bad)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2 and proc.stdout == ""
    assert len(proc.stderr.strip().splitlines()) == 1 and "Traceback" not in proc.stderr
    good = tmp_path / "good.npz"
    save_model(ds.dss(np.diag([-1.0, -2.0]), [[1.0], [0.0]], [[1.0, 1.0]], 0, np.eye(2)), good)
    proc = subprocess.run(
        [_sys.executable, "-m", "descriptor.cli", "analyze", str(good), "--json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0
    doc = json.loads(proc.stdout)
    (mode,) = doc["controllability"]["uncontrollable_eigenvalues"]
    assert abs(mode["re"] + 2.0) < 1e-12 and mode["im"] == 0.0


def test_closed_pipe_ends_quietly(tmp_path):
    """``descriptor analyze M --json | head -1``: the reader closes the pipe.  The standard
    output is a pipe whose read end is closed before the process starts, so every write
    fails with EPIPE; the process must end with exit code 141 (128 + SIGPIPE) and nothing
    on stderr (no BrokenPipeError traceback, no "Exception ignored" at exit)."""
    good = tmp_path / "good.npz"
    save_model(ds.dss(np.diag([-1.0, -2.0]), [[1.0], [0.0]], [[1.0, 1.0]], 0, np.eye(2)), good)
    read_end, write_end = os.pipe()
    os.close(read_end)
    try:
        proc = subprocess.run(
            [_sys.executable, "-m", "descriptor.cli", "analyze", str(good), "--json"],
            stdout=write_end,
            stderr=subprocess.PIPE,
            text=True,
            timeout=120,
        )
    finally:
        os.close(write_end)
    assert proc.returncode == 141, proc.stderr
    assert proc.stderr == ""


# --------------------------------------------------------------------------------------------
# singular models (issue 17): the Kronecker structure instead of a bare refusal
# --------------------------------------------------------------------------------------------


def _singular_model(tmp_path, seed=1):
    """sE - A = L1 (+) L1^T (+) (s - 2) (+) N2 hidden by orthogonal Q, Z: a constructed pencil
    of known structure (right index 1, left index 1, finite eigenvalue 2, one infinite
    elementary divisor of degree 2, normal rank 5 of 6)."""
    import scipy.linalg as sla

    E = sla.block_diag([[1.0, 0.0]], [[1.0], [0.0]], [[1.0]], [[0.0, 1.0], [0.0, 0.0]])
    A = sla.block_diag([[0.0, 1.0]], [[0.0], [1.0]], [[2.0]], np.eye(2))
    rng = np.random.default_rng(seed)
    Q = np.linalg.qr(rng.standard_normal((6, 6)))[0]
    Z = np.linalg.qr(rng.standard_normal((6, 6)))[0]
    A, E = Q @ A @ Z, Q @ E @ Z
    path = tmp_path / "singular.json"
    doc = {"A": A.tolist(), "B": np.ones((6, 1)).tolist(), "C": np.ones((1, 6)).tolist()}
    path.write_text(json.dumps({**doc, "E": E.tolist(), "name": "kron"}))
    return str(path), A, E


def test_require_regular_refuses_a_singular_model_with_its_structure_on_one_line(tmp_path, capsys):
    path, _, _ = _singular_model(tmp_path)
    code, out, err = run(capsys, "analyze", path, "--require-regular")
    assert code == 2 and out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("descriptor analyze: error: ")
    for needle in (
        "singular",
        "normal rank 5 of 6",
        "right Kronecker indices [1]",
        "left Kronecker indices [1]",
        "infinite elementary divisors [2]",
        "--require-regular",
    ):
        assert needle in lines[0], needle


def test_a_singular_model_gets_its_kronecker_structure_as_the_report(tmp_path, capsys):
    path, A, E = _singular_model(tmp_path)
    code, out, err = run(capsys, "analyze", path)
    assert code == 0 and err == ""
    assert "Singular model" in out and "(kron)" in out
    for needle in ("normal rank                    5", "[1]  (blocks L_k)", "[2]"):
        assert needle in out, needle
    code, out, err = run(capsys, "analyze", path, "--json")
    assert code == 0 and err == ""
    doc = json.loads(out)
    st = ds.pencil_structure(A, E)
    assert doc["model"] == {"source": path, "name": "kron"}
    assert doc["regular"] is False
    assert doc["structure"]["right_indices"] == [1] == list(st.right_indices)
    assert doc["structure"]["left_indices"] == [1] == list(st.left_indices)
    assert doc["structure"]["infinite_divisors"] == [2]
    assert doc["structure"]["normal_rank"] == 5
    (z,) = doc["structure"]["finite_eigenvalues"]
    assert abs(z["re"] - 2.0) < 1e-10 and abs(z["im"]) < 1e-10


def test_require_regular_leaves_regular_models_alone(capsys):
    code, out, _ = run(capsys, "analyze", "--example", "rlc", "--json", "--require-regular")
    assert code == 0
    doc = json.loads(out)
    assert doc == json.loads(
        json.dumps({"model": doc["model"], **ds.structure_report(load_example("rlc")).to_dict()})
    )


def test_analyze_prints_small_poles_with_significant_digits(tmp_path, capsys):
    """Poles -1e-9 +- 2e-9j (the eigenvalues of [[-1, 2], [-2, -1]] 1e-9, by hand) are
    printed with significant digits, not as [0, 0] (issue 17)."""
    path = tmp_path / "slow.json"
    A = (1e-9 * np.array([[-1.0, 2.0], [-2.0, -1.0]])).tolist()
    doc = {"A": A, "B": [[1.0], [1.0]], "C": [[1.0, 1.0]], "E": np.eye(2).tolist()}
    path.write_text(json.dumps(doc))
    code, out, _ = run(capsys, "analyze", str(path))
    assert code == 0
    assert "-1e-09+2e-09j" in out and "-1e-09-2e-09j" in out, out
