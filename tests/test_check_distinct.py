"""check compiles each distinct preprocessed program once, remembers the verdicts across runs,
forgets nothing it should not (a changed source is compiled again), and gives the same results
on a Dask cluster, one of whose workers dies mid-run, as locally."""

from __future__ import annotations

import os
import shutil

import pytest

import customlit
from customlit import check_batches, check_distinct

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
UNLIT = os.path.join(ROOT, "graphs", "unlit.yaml")


def _results(result) -> list[tuple]:
    return [(r.pass_name, r.language, r.keywords, r.ok, r.stage, r.message) for r in result.results]


@pytest.fixture
def cache(tmp_path, monkeypatch):
    folder = tmp_path / "cache"
    monkeypatch.setenv("CUSTOMLIT_CACHE_DIR", str(folder))
    return folder


def test_the_cache_is_reused_across_runs_and_a_source_change_compiles_again(tmp_path, cache):
    graph = tmp_path / "unlit.yaml"
    shutil.copy(UNLIT, graph)
    first = customlit.check(str(graph), variants="each", language="glsl")
    p = first.programs
    assert first.ok and p.variants == len(first.results) and p.cached == 0 and p.compiled == p.distinct > 0
    assert any(n.endswith(".ok") for n in os.listdir(cache / "check"))

    again = customlit.check(str(graph), variants="each", language="glsl")
    assert _results(again) == _results(first)
    assert (again.programs.compiled, again.programs.cached) == (0, p.distinct)

    graph.write_text(graph.read_text().replace("Edge: 0.25", "Edge: 0.3"))
    edited = customlit.check(str(graph), variants="each", language="glsl")
    assert edited.ok and edited.programs.distinct == p.distinct
    assert edited.programs.compiled == p.distinct and edited.programs.cached == 0  # every fragment reads the edit


def test_variants_that_preprocess_alike_are_one_program_and_results_match_one_by_one(cache, monkeypatch):
    result = customlit.check(UNLIT, variants="pairwise", language="glsl")
    p = result.programs
    assert result.ok and p.variants == len(result.results) == 40
    assert 0 < p.distinct < p.variants  # many pairwise variants differ only in lines preprocessed away

    # Every variant compiled on its own (the dedupe turned off) gives the same verdicts.
    class Off(check_distinct.GraphCheck):
        def finish(self):
            self.close()
            return frozenset(), check_distinct.ProgramCounts()

    monkeypatch.setattr(check_distinct, "GraphCheck", Off)
    alone = customlit.check(UNLIT, variants="pairwise", language="glsl")
    assert _results(alone) == _results(result)


def test_a_dask_cluster_losing_a_worker_gives_the_local_results(tmp_path, monkeypatch):
    distributed = pytest.importorskip("distributed")
    monkeypatch.setenv("CUSTOMLIT_CACHE_DIR", str(tmp_path / "local"))
    local = customlit.check(UNLIT, variants="each", language="hlsl")
    assert local.programs.compiled > 3 * check_distinct.HLSL_COMPILES_PER_BATCH  # several batches

    monkeypatch.setenv("CUSTOMLIT_CACHE_DIR", str(tmp_path / "dask"))
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  silence_logs=40) as cluster:
        killed = []
        run_batches = check_batches.run_batches

        def kill_one_after_the_first_batch(done: int, total: int) -> None:
            if not killed:
                nanny = next(iter(cluster.workers.values()))
                pid = nanny.process.process.pid
                os.kill(pid, 9)  # a worker lost mid-run, its tasks in flight
                killed.append(pid)

        def watched(fn, batches, jobs=None, scheduler=None, progress=None):
            out = run_batches(fn, batches, jobs, scheduler, kill_one_after_the_first_batch)
            assert len(out) == len(batches) and None not in out  # every batch ran on the cluster
            return out

        monkeypatch.setattr(check_distinct, "run_batches", watched)
        remote = customlit.check(UNLIT, variants="each", language="hlsl", scheduler=cluster.scheduler_address)
    assert killed
    assert _results(remote) == _results(local)
    assert (remote.programs.distinct, remote.programs.compiled) == (local.programs.distinct, local.programs.compiled)


def test_an_unreachable_scheduler_is_a_positioned_error(run_cli, cache):
    pytest.importorskip("distributed")
    code, out, err = run_cli("check", UNLIT, "--variants", "default", "--language", "hlsl",
                             "--scheduler", "tcp://127.0.0.1:9")
    assert code == 2 and err.startswith("<command line>:1:1: error: cannot reach the Dask scheduler"), err
    assert "Traceback" not in err


def test_the_result_cache_is_pruned_by_age_and_by_count(tmp_path, cache):
    from customlit import check_cache

    folder = tmp_path / "entries"
    folder.mkdir()
    for i in range(10):
        path = folder / f"k{i}{check_cache.SUFFIX}"
        path.write_bytes(b"ok\n")
        os.utime(path, (1000.0 + i, 1000.0 + i))  # k0 least recently used
    (folder / "other.txt").write_text("not an entry")
    assert check_cache.prune_old(str(folder), age_s=1e12, cap=8 * check_cache.ENTRY_DISK_BYTES) == 4
    assert sorted(os.listdir(folder)) == ["k4.ok", "k5.ok", "k6.ok", "k7.ok", "k8.ok", "k9.ok", "other.txt"]
    assert check_cache.prune_old(str(folder), age_s=60.0) == 6  # all far older than a minute
    assert os.listdir(folder) == ["other.txt"]


def test_a_keyword_no_line_tests_is_left_out_of_a_glsl_stages_input():
    text = "#version 330 core\n#define _TESTED\n#define _IGNORED\n#if defined(_TESTED)\nfloat a;\n#endif\n"
    assert check_distinct.unnamed_defines_dropped(text) == \
        "#version 330 core\n#define _TESTED\n#if defined(_TESTED)\nfloat a;\n#endif\n"
    assert check_distinct.unnamed_defines_dropped(text.replace("float a;", "float _IGNORED;")) == \
        text.replace("float a;", "float _IGNORED;")  # named in the code: kept


def test_variants_with_the_same_input_are_preprocessed_once(cache, monkeypatch):
    sent = []
    submit = check_distinct._Library.submit_preprocess

    def counted(self, jobs, *a, **k):
        sent.extend(jobs)
        return submit(self, jobs, *a, **k)

    monkeypatch.setattr(check_distinct._Library, "submit_preprocess", counted)
    result = customlit.check(UNLIT, variants="pairwise", language="glsl")
    assert result.ok and 0 < len(sent) < 2 * len(result.results)  # two stages a variant, fewer sent
