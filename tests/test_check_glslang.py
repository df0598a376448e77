"""The in-process glslang (check_glslang.py, run in check_worker.py's processes) accepts and
rejects what check.py's glslangValidator command lines accept and reject, with the same first
error (line and message), on good and bad GLSL and HLSL stages: defines, the entry point, and
URP stub includes resolved through the include callback as the command line resolves them.
Every way the check reaches a verdict is compared: a stage compiled whole, a kept preprocessed
shader parsed, and an HLSL stage parsed from its sibling stage's preprocessed text."""

from __future__ import annotations

import os
import re

import pytest

from conftest import one_worker_pool
from customlit.check import compile_glsl_stage, compile_hlsl_stage, stub_root
from customlit.check_glslang import Stage, Verdict

GOOD_VERT = "#version 330 core\nlayout(location = 0) in vec3 p;\nvoid main() { gl_Position = vec4(p, 1.0); }\n"
GOOD_FRAG = "#version 330 core\nout vec4 c;\nuniform float k;\nvoid main() { c = vec4(k); }\n"
GLSL = {
    "good vert": ("vert", GOOD_VERT),
    "good frag": ("frag", GOOD_FRAG),
    "undeclared": ("frag", "#version 330 core\nout vec4 c;\nvoid main() {\n  c = vec4(nope);\n}\n"),
    "type mismatch": ("frag", "#version 330 core\nout vec4 c;\nvoid main() { vec3 v = vec2(1.0); c = vec4(1.0); }\n"),
    "syntax": ("vert", "#version 330 core\nvoid main() { gl_Position = vec4(1.0) }\n"),
    "no main": ("frag", "#version 330 core\nout vec4 c;\nvoid other() { c = vec4(1.0); }\n"),
    "bad version": ("frag", "#version 999\nvoid main() {}\n"),
    "#error": ("frag", "#version 330 core\n#define X 1\n#if X\n#error sabotaged\n#endif\nvoid main() {}\n"),
    "es 300 precision": ("frag", "#version 300 es\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n"),
    "no version": ("vert", "void main() { gl_Position = vec4(1.0); }\n"),
    "frag builtin in vert": ("vert", "#version 330 core\nvoid main() { gl_Position = gl_FragCoord; }\n"),
    "an include": ("frag", '#version 330 core\n#extension GL_GOOGLE_include_directive : require\n'
                   '#include "x.glsl"\nvoid main() {}\n'),
}

PASS = """#include "Packages/com.unity.render-pipelines.universal/ShaderLibrary/Core.hlsl"
#include "Local.hlsl"
struct Attributes { float4 positionOS : POSITION; };
struct Varyings { float4 positionCS : SV_POSITION; };
Varyings vert(Attributes input) {
    Varyings o;
    o.positionCS = TransformObjectToHClip(input.positionOS.xyz);
    return o;
}
half4 frag(Varyings input) : SV_Target {
#if defined(BROKEN_ON)
    return half4(undeclared_thing, 1);
#endif
    return half4(LocalTint(), 1);
}
"""
LOCAL = "half3 LocalTint() { return half3(1, 0.5, 0.25); }\n"
V = "CUSTOMLIT_URP_VERSION=17"
HLSL = {
    "good": (PASS, (V,)),
    "a define breaks frag": (PASS, ("BROKEN_ON=1", V)),
    "missing include": ('#include "Nowhere.hlsl"\n' + PASS, (V,)),
    "system include": ("#include <Local.hlsl>\n" + PASS, (V,)),
    "no frag entry": (PASS.replace("half4 frag(", "half4 fragment("), (V,)),
    "undeclared in vert": (PASS.replace("input.positionOS.xyz", "input.positionOS.xyzw + nothing"), (V,)),
    "define value": ("#if VALUE != 2\n#error wrong value\n#endif\n" + PASS, ("VALUE=2", V)),
    "define value wrong": ("#if VALUE != 2\n#error wrong value\n#endif\n" + PASS, ("VALUE=3", V)),
    "no stub version": (PASS, ()),
}

_ERROR = re.compile(r"^ERROR:\s*(?:(?:.*?):(\d+):)?\s*(.*)$")


def first_error(log: str) -> tuple[str, str] | None:
    """(line, message) of the first ERROR line, the file's name left out (the command line names
    its temporary file, the library its string)."""
    for line in log.splitlines():
        m = _ERROR.match(line.strip())
        if m:
            return (m.group(1) or "", m.group(2))
    return None


pool = pytest.fixture(scope="module", name="pool")(one_worker_pool)  # one worker for the module


def _verdicts(pool, stages: list[Stage]) -> list:
    """Each stage compiled whole, and preprocessed then parsed (as the check does; a stage
    that does not preprocess has no key, and the check compiles its variants one by one)."""
    whole = [r[2] for r in pool.map("compile", stages)]
    kept = [r[2][0] for r in pool.map("preprocess", stages)]
    parsed = [r[2] for r in pool.map("parse", [(h, None, s.entry) for h, s in zip(kept, stages, strict=True)])]
    pool.drop()
    return [(w, p if h is not None else Verdict(False, w.log)) for w, p, h in zip(whole, parsed, kept, strict=True)]


@pytest.mark.parametrize("name", list(GLSL))
def test_glsl_stages_get_the_command_lines_verdict_and_first_error(pool, tmp_path, name):
    stage, text = GLSL[name]
    cli = compile_glsl_stage(text, stage, str(tmp_path))
    (whole, parsed), = _verdicts(pool, [Stage("glsl", stage, text)])
    for v in (whole, parsed):
        assert v.ok == (cli is None), (name, cli, v.log)
        if cli is not None:
            assert first_error(v.log) == first_error(cli), (v.log, cli)


@pytest.mark.parametrize("name", list(HLSL))
@pytest.mark.parametrize("stage", ["vert", "frag"])
def test_hlsl_stages_get_the_command_lines_verdict_and_first_error(pool, tmp_path, name, stage):
    text, defines = HLSL[name]
    work = tmp_path / "w"
    work.mkdir()
    (work / "Pass.hlsl").write_text(text)
    (work / "Local.hlsl").write_text(LOCAL)
    includes = [stub_root(), str(work)]
    cli = compile_hlsl_stage(str(work / "Pass.hlsl"), stage, stage, list(defines), includes, str(work))
    s = Stage("hlsl", stage, text, entry=stage, defines=defines, include_dirs=tuple(includes), folder=str(work))
    (whole, parsed), = _verdicts(pool, [s])
    for v in (whole, parsed):
        assert v.ok == (cli is None), (name, cli, v.log)
        if cli is not None:
            assert first_error(v.log) == first_error(cli), (v.log, cli)


@pytest.mark.parametrize("name", list(HLSL))
def test_an_hlsl_stage_parsed_from_its_sibling_stages_text_gets_its_own_verdict(pool, tmp_path, name):
    """The check preprocesses an HLSL pass once per define set and parses the other stage from
    that text: the text is the same whichever stage preprocessed it, and the verdict the
    command line's for that stage."""
    text, defines = HLSL[name]
    work = tmp_path / "w"
    work.mkdir()
    (work / "Pass.hlsl").write_text(text)
    (work / "Local.hlsl").write_text(LOCAL)
    includes = (stub_root(), str(work))
    stages = [Stage("hlsl", st, text, entry=st, defines=defines, include_dirs=includes, folder=str(work))
              for st in ("vert", "frag")]
    (hv, dv), (hf, df) = [r[2] for r in pool.map("preprocess", stages)]
    if hv is None:  # no key: the check compiles this pass's variants one by one
        assert hf is None
        pool.drop()
        return
    assert dv == df  # glslang's HLSL preprocessor defines nothing per stage
    for own, other, st in ((hv, "frag", "frag"), (hf, "vert", "vert")):
        cli = compile_hlsl_stage(str(work / "Pass.hlsl"), st, st, list(defines), list(includes), str(work))
        (_w, _g, v), = pool.map("parse", [(own, other, st)])
        assert v.ok == (cli is None), (name, st, cli, v.log)
        if cli is not None:
            assert first_error(v.log) == first_error(cli), (v.log, cli)
    pool.drop()


def test_a_sample_pass_compiles_as_on_the_command_line(pool, tmp_path):
    """A real generated pass (lit's ForwardLit) with a keyword set, through the stub tree."""
    import customlit
    from customlit.check import hlsl_pass_sources
    from customlit.targets.urp import urp_output

    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    result = customlit.build(os.path.join(root, "graphs", "lit.yaml"), out=str(tmp_path / "out"))
    del result
    from customlit.api import _compile_all, _Errors, _profile, graph_files

    errors = _Errors()
    cg = _compile_all(graph_files([os.path.join(root, "graphs", "lit.yaml")], errors), _profile(None), False,
                      errors)[0][0]
    out = urp_output(cg)
    (tmp_path / out.include_name).write_text(out.include)
    src = hlsl_pass_sources(out.shader)["ForwardLit"]
    (tmp_path / "ForwardLit.hlsl").write_text(src)
    defines = ("_MAIN_LIGHT_SHADOWS=1", "_ADDITIONAL_LIGHTS=1", "CUSTOMLIT_URP_VERSION=17")
    includes = (stub_root(), str(tmp_path))
    for st in ("vert", "frag"):
        cli = compile_hlsl_stage(str(tmp_path / "ForwardLit.hlsl"), st, st, list(defines), list(includes),
                                 str(tmp_path))
        s = Stage("hlsl", st, src, entry=st, defines=defines, include_dirs=includes, folder=str(tmp_path))
        (whole, parsed), = _verdicts(pool, [s])
        assert cli is None and whole.ok and parsed.ok, (cli, whole.log)
