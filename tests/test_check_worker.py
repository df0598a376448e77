"""A glslang worker that dies (a shader that crashes glslang, or a worker told to abort) costs
that request its answer and is replaced; a check whose stage crashes a worker still reports
every variant as the command line would (the crashed stage's variants are compiled by
glslangValidator), and a check without the library gives the same results."""

from __future__ import annotations

import os

import pytest

import customlit
from customlit import check_distinct, check_worker
from customlit.check_glslang import Stage

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
UNLIT = os.path.join(ROOT, "graphs", "unlit.yaml")
GOOD = Stage("glsl", "frag", "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n")
#: A 100,000-term sum: glslang 13.1.1 overflows its stack walking the tree (a segfault).
CRASH = Stage("glsl", "frag", "#version 330 core\nout vec4 c;\nvoid main() { float x = 1.0; c = vec4(x"
              + "+x" * 100_000 + "); }\n")


def _results(result) -> list[tuple]:
    return [(r.pass_name, r.language, r.keywords, r.ok, r.stage, r.message) for r in result.results]


def test_a_crashing_shader_costs_its_answer_and_the_worker_is_replaced(pool):
    first = pool.workers[0].proc.pid
    out = pool.map("compile", [GOOD, CRASH, GOOD], chunk=1)
    assert out[1] is None and pool.lost == 1
    assert out[0][2].ok and out[2][2].ok  # the stage after the crash ran on a new worker
    assert pool.workers[0].proc.pid != first


def test_jobs_queued_together_are_each_answered_in_item_order(pool):
    first = pool.submit("compile", [GOOD, GOOD], chunk=1)
    second = pool.submit("compile", [Stage("glsl", "frag", "not glsl"), GOOD], chunk=1)
    assert [a[2].ok for a in second.result()] == [False, True]
    assert [a[2].ok for a in first.result()] == [True, True]


def test_a_request_that_cannot_be_sent_costs_its_answer_not_the_job(pool):
    out = pool.map("compile", [GOOD, lambda: None, GOOD], chunk=1)  # a lambda does not pickle
    assert out[1] is None and out[0][2].ok and out[2][2].ok


def test_an_aborted_worker_is_replaced_for_the_next_request(pool):
    assert pool.map("abort", [None]) == [None] and pool.lost == 1
    (_w, _gen, verdict), = pool.map("compile", [GOOD])
    assert verdict.ok


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("CUSTOMLIT_CACHE_DIR", str(tmp_path / "cache"))


def test_a_check_whose_stage_crashes_a_worker_reports_what_the_command_line_does(cache, tmp_path, monkeypatch):
    expected = customlit.check(UNLIT, variants="each", language="glsl")
    monkeypatch.setenv("CUSTOMLIT_CACHE_DIR", str(tmp_path / "again"))
    real = check_distinct._library_stage
    crashed = []

    def one_crashes(job, files, work):
        stage = real(job, files, work)
        if job.language == "glsl" and job.stage == "frag" and (not crashed or crashed[0] == job.text):
            crashed[:1] = [job.text]
            return CRASH  # this stage's text, as the worker sees it, crashes glslang
        return stage

    monkeypatch.setattr(check_distinct, "_library_stage", one_crashes)
    pools = [p for p in check_worker._pools.values() if p is not None]
    lost_before = sum(p.lost for p in pools)
    result = customlit.check(UNLIT, variants="each", language="glsl")
    pools = [p for p in check_worker._pools.values() if p is not None]
    assert crashed and sum(p.lost for p in pools) > lost_before  # a worker died, and was replaced
    assert _results(result) == _results(expected)  # glslangValidator compiled the crashed stage's variants
    assert result.ok


def test_without_the_library_glslangValidator_gives_the_same_results(cache, tmp_path, monkeypatch):
    with_library = customlit.check(UNLIT, variants="pairwise")
    assert not with_library.programs.without_library
    monkeypatch.setenv("CUSTOMLIT_CACHE_DIR", str(tmp_path / "without"))
    monkeypatch.setattr(check_worker, "pool", lambda size: None)
    without = customlit.check(UNLIT, variants="pairwise")
    assert without.programs.without_library
    assert _results(without) == _results(with_library)
    assert with_library.programs.variants == without.programs.variants


def test_without_the_library_the_verbose_summary_says_so_once(run_cli, cache, monkeypatch):
    monkeypatch.setattr(check_worker, "pool", lambda size: None)
    code, out, _err = run_cli("check", UNLIT, "--variants", "default", "--language", "glsl", "-v")
    assert code == 0 and out.count("glslang's shared library could not be loaded") == 1, out
    code, out, _err = run_cli("check", UNLIT, "--variants", "default", "--language", "glsl", "--jobs", "1")
    assert code == 0 and "could not be loaded" not in out  # only -v says it


def test_one_job_is_one_worker(cache, tmp_path):
    result = customlit.check(UNLIT, variants="default", language="hlsl", jobs=1)
    assert result.ok and result.programs.compiled == result.programs.distinct > 0
    one = check_worker._pools.get(1)
    assert one is not None and len(one.workers) == 1
