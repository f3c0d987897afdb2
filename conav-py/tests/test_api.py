"""The public names: each documented (help(conav.Map) is useful), each in the type stubs, and
the stubs name nothing the module lacks."""

import ast
import inspect
import pathlib

import conav

STUB = pathlib.Path(conav.__file__).with_name("__init__.pyi")


def test_every_public_name_is_documented():
    missing = []
    for name in conav.__all__:
        obj = getattr(conav, name)
        if inspect.isclass(obj) or callable(obj):
            if not (obj.__doc__ or "").strip():
                missing.append(name)
            if inspect.isclass(obj) and not issubclass(obj, BaseException):
                for member, value in vars(obj).items():
                    if not member.startswith("_") and not (getattr(value, "__doc__", "") or "").strip():
                        missing.append(f"{name}.{member}")
    assert not missing, missing


def test_stubs_match_the_module():
    tree = ast.parse(STUB.read_text())
    stubbed = {n.name for n in tree.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    stubbed |= {t.id for n in tree.body if isinstance(n, ast.AnnAssign) for t in [n.target]}
    public = set(conav.__all__)
    assert public <= stubbed, f"not in the stubs: {public - stubbed}"
    aliases = {"Complex", "Points", "Errors", "Path"}
    assert stubbed - aliases <= public, f"stubbed but not exported: {stubbed - aliases - public}"
    assert (STUB.parent / "py.typed").exists()
    for cls in [conav.Scene, conav.Map, conav.Navigation, conav.SphereNavigation, conav.Kinematic,
                conav.Dynamic, conav.Unicycle, conav.Controller, conav.Run, conav.Simulation,
                conav.AtlasRun, conav.AtlasSimulation]:
        node = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == cls.__name__)
        in_stub = {m.name for m in node.body if isinstance(m, ast.FunctionDef)}
        in_stub |= {m.target.id for m in node.body if isinstance(m, ast.AnnAssign)}
        actual = {m for m in vars(cls) if not m.startswith("_")}
        assert actual <= in_stub, f"{cls.__name__}: not in the stubs: {actual - in_stub}"
