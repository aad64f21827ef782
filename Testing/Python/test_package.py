"""The package as users meet it: documented, typed API; the `strainmorph` command; the install tree."""
import importlib
import inspect
import io
import os
import pathlib
import subprocess
import sys

import pytest

import strainmorph
from strainmorph.progress import ProgressBar

BUILD = pathlib.Path(os.environ.get("STRAINMORPH_BUILD_DIR", pathlib.Path(strainmorph.__file__).parents[4]))


MODULES = ["series", "outlines", "curves", "render", "parallel", "progress", "__main__"]


def public_functions():
    """Every public function of the package and of each of its modules."""
    for module_name in MODULES:
        module = importlib.import_module(f"strainmorph.{module_name}")
        for name, value in inspect.getmembers(module, inspect.isfunction):
            if not name.startswith("_") and value.__module__ == module.__name__:
                yield f"{module_name}.{name}", value


@pytest.mark.parametrize("name, function", list(public_functions()))
def test_public_functions_have_docstrings_and_type_hints(name, function):
    assert inspect.getdoc(function), f"{name} has no docstring"
    signature = inspect.signature(function)
    missing = [p for p in signature.parameters.values() if p.annotation is inspect.Parameter.empty
               and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)]
    assert not missing, f"{name}: parameters without type hints: {[p.name for p in missing]}"
    assert signature.return_annotation is not inspect.Signature.empty, f"{name} has no return type"


def test_package_exports_only_documented_functions():
    documented = {function for _, function in public_functions()}
    exported = [getattr(strainmorph, name) for name in strainmorph.__all__]
    assert all(value in documented for value in exported if inspect.isfunction(value))


def test_filters_are_documented():
    for cls in (strainmorph.vtkIsomorphicMeshFilter, strainmorph.vtkStrainInterpolationMorph):
        assert "@brief" not in (cls.__doc__ or "") and len(cls.__doc__ or "") > 200


class Terminal(io.StringIO):
    def isatty(self):
        return True


def test_progress_bar_redraws_one_line_on_a_terminal_and_is_silent_elsewhere():
    terminal = Terminal()
    bar = ProgressBar(4, "morph", terminal, width=8)
    for k in range(1, 5):
        bar.update(k, f"frame {k}")
    bar.close()
    text = terminal.getvalue()
    assert text.count("\r") == 4 and text.endswith("\n") and text.count("\n") == 1
    last = text.rsplit("\r", 1)[1]
    assert "[########] 4/4" in last and "frame 4" in last
    assert "[##......] 1/4" in text.split("\r")[1]
    pipe = io.StringIO()
    quiet = ProgressBar(4, "morph", pipe)
    quiet.update(2)
    quiet.close()
    assert pipe.getvalue() == ""


def clean_environment():
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "LD_LIBRARY_PATH", "PV_PLUGIN_PATH")}
    return env


def test_build_tree_command_runs_without_any_python_path(tmp_path):
    data = pathlib.Path(__file__).resolve().parents[2] / "Data"
    result = subprocess.run([str(BUILD / "bin" / "strainmorph"), data / "bar_source.vtu", data / "bar_target.vtu",
                             "-o", tmp_path / "bar.pvd", "--frames", "3"],
                            capture_output=True, text=True, env=clean_environment(), timeout=300)
    assert result.returncode == 0, result.stderr
    assert (tmp_path / "bar.pvd").is_file() and (tmp_path / "bar_0002.vtu").is_file()


SITE_SCRIPT = """
import runpy, site, sys
prefix = sys.argv[1]
# What an interpreter installed in `prefix` searches by itself (Debian's site rules).
for directory in site.getsitepackages([prefix]):
    site.addsitedir(directory)
sys.argv = sys.argv[2:]
runpy.run_path(sys.argv[0], run_name="__main__")
"""

CHECK_SCRIPT = """
import sys
import strainmorph
from strainmorph import vtkIsomorphicMeshFilter, vtkStrainInterpolationMorph
print(strainmorph.__file__)
"""


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    prefix = tmp_path_factory.mktemp("prefix")
    subprocess.run(["cmake", "--install", str(BUILD), "--prefix", str(prefix)], check=True,
                   capture_output=True, timeout=300)
    return prefix


FRONT_ENDS = ["/usr/bin/python3", "/usr/bin/pvpython", "/usr/bin/pvbatch"]


def run_script(interpreter, script, *args, env):
    """Runs a script file (pvbatch takes no -c) and returns the completed process."""
    return subprocess.run([interpreter, str(script), *map(str, args)], capture_output=True, text=True,
                          env=env, timeout=300)


@pytest.mark.parametrize("interpreter", FRONT_ENDS)
def test_installed_package_is_found_in_the_prefix_site_directory(installed, tmp_path, interpreter):
    site_script, check = tmp_path / "site_run.py", tmp_path / "check.py"
    site_script.write_text(SITE_SCRIPT)
    check.write_text(CHECK_SCRIPT)
    result = run_script(interpreter, site_script, installed, check, env=clean_environment())
    assert result.returncode == 0, result.stderr
    package = pathlib.Path(result.stdout.strip().splitlines()[-1])
    assert installed in package.parents and "dist-packages" in package.parts


@pytest.mark.parametrize("interpreter", FRONT_ENDS)
def test_build_tree_package_imports_in_every_front_end(tmp_path, interpreter):
    check = tmp_path / "check.py"
    check.write_text(CHECK_SCRIPT)
    package_parent = pathlib.Path(strainmorph.__file__).resolve().parents[1]
    result = run_script(interpreter, check, env=dict(clean_environment(), PYTHONPATH=str(package_parent)))
    assert result.returncode == 0, result.stderr
    assert pathlib.Path(result.stdout.strip().splitlines()[-1]).resolve().parents[1] == package_parent


def test_installed_command_and_plugin_work(installed, tmp_path):
    data = pathlib.Path(__file__).resolve().parents[2] / "Data"
    command = installed / "bin" / "strainmorph"
    assert command.read_text().startswith("#!/usr/bin/python3\n") and os.access(command, os.X_OK)
    result = subprocess.run([sys.executable, "-c", SITE_SCRIPT, str(installed), str(command),
                             data / "letter_O.vtp", data / "letter_D.vtp", "-o", tmp_path / "OD.pvd",
                             "--frames", "3", "--quiet"],
                            capture_output=True, text=True, env=clean_environment(), timeout=300)
    assert result.returncode == 0, result.stderr
    assert (tmp_path / "OD_0002.vtu").is_file()
    plugin = installed / "lib" / "paraview-5.11" / "plugins" / "StrainMorphPlugin" / "StrainMorphPlugin.so"
    load = ("from paraview.simple import *\n"
            f"LoadPlugin({str(plugin)!r}, remote=False, ns=globals())\n"
            "print('has filters', 'StrainInterpolationMorph' in globals() and 'IsomorphicMeshes' in globals())\n")
    result = subprocess.run(["/usr/bin/pvpython", "-c", load], capture_output=True, text=True,
                            env=clean_environment(), timeout=300)
    assert "has filters True" in result.stdout, result.stdout + result.stderr
